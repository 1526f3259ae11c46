# model-eval: evaluate a generated model at one state, print JSON (codegen/README.md).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Its input reader (text and JSON, the state's checks): also the fuzz target's code (test/fuzz/fuzz_model_eval.cpp).
add_library(rmpwbc_model_eval_input STATIC model_eval_input.cpp)
add_library(rmpwbc::model_eval_input ALIAS rmpwbc_model_eval_input)
target_link_libraries(rmpwbc_model_eval_input PUBLIC rmpwbc_options PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(rmpwbc_model_eval_input PRIVATE ${RMPWBC_HOST_TOOL_OPTIONS})
add_executable(model-eval model_eval.cpp)
target_link_libraries(model-eval PRIVATE rmpwbc::model_pat rmpwbc::model_mini_cheetah rmpwbc::model_reference
                                         rmpwbc::model_eval_input nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(model-eval PRIVATE RMPWBC_PAT_URDF="${PROJECT_SOURCE_DIR}/codegen/robots/pat.urdf"
                                              RMPWBC_MINI_CHEETAH_URDF="${PROJECT_SOURCE_DIR}/codegen/robots/mini_cheetah.urdf")
target_compile_options(model-eval PRIVATE ${RMPWBC_HOST_TOOL_OPTIONS})
