# The generated robot models against the reference implementation, invariants and finite differences; the code
# generator on malformed descriptions; the model benchmark. Test suites are named model* (ctest -R model).
set(_model_libs rmpwbc::model_pat rmpwbc::model_mini_cheetah rmpwbc::model_reference)
foreach(_algorithm kinematics mass_matrix bias gravity center_of_mass allocation description)
  rmpwbc_add_test(test_model_${_algorithm} SOURCES test_model_${_algorithm}.cpp LIBS ${_model_libs} LABELS model)
endforeach()
find_package(tinyxml2 REQUIRED)
target_link_libraries(test_model_description PRIVATE tinyxml2::tinyxml2)

rmpwbc_add_test(test_model_fast_sincos SOURCES test_model_fast_sincos.cpp LIBS rmpwbc_options LABELS model)

rmpwbc_add_test(test_model_codegen_errors SOURCES test_model_codegen_errors.cpp LABELS model)
target_compile_definitions(test_model_codegen_errors PRIVATE RMPWBC_CODEGEN_EXE="$<TARGET_FILE:rmpwbc-codegen>")
add_dependencies(test_model_codegen_errors rmpwbc-codegen)

rmpwbc_add_test(test_model_eval SOURCES test_model_eval.cpp LIBS rmpwbc::model_pat LABELS model)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(test_model_eval PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_model_eval PRIVATE RMPWBC_MODEL_EVAL_EXE="$<TARGET_FILE:model-eval>")
add_dependencies(test_model_eval model-eval)

rmpwbc_add_benchmark(bench_model SOURCES bench_model.cpp LIBS ${_model_libs})
if(TARGET bench_model)
  target_compile_definitions(bench_model PRIVATE RMPWBC_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
