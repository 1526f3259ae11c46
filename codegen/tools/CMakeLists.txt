# model-eval: evaluate a generated model at one state, print JSON (codegen/README.md).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
add_executable(model-eval model_eval.cpp)
target_link_libraries(model-eval PRIVATE rmpwbc::model_pat rmpwbc::model_mini_cheetah rmpwbc::model_reference
                                         nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(model-eval PRIVATE RMPWBC_PAT_URDF="${PROJECT_SOURCE_DIR}/codegen/robots/pat.urdf"
                                              RMPWBC_MINI_CHEETAH_URDF="${PROJECT_SOURCE_DIR}/codegen/robots/mini_cheetah.urdf")
target_compile_options(model-eval PRIVATE ${RMPWBC_HOST_TOOL_OPTIONS})
