# Tests and benchmarks. Each area has its own folder with a CMakeLists.txt; helpers below keep them uniform.
find_package(GTest REQUIRED)

add_library(rmpwbc_test_support STATIC support/allocation_counter.cpp)
target_link_libraries(rmpwbc_test_support PUBLIC rmpwbc_options rmpwbc::hal_alloc GTest::gtest GTest::gtest_main)

# rmpwbc_add_test(<name> SOURCES a.cpp ... LIBS lib ... [LABELS l ...])
# One executable per test file group, registered with ctest under its gtest names.
function(rmpwbc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rmpwbc_test_support ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE EIGEN_RUNTIME_NO_MALLOC
                             RMPWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RMPWBC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# rmpwbc_add_benchmark(<name> SOURCES ... LIBS ...): built by default, run only by `make bench`.
function(rmpwbc_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT RMPWBC_BUILD_BENCHMARKS)
    return()
  endif()
  find_package(benchmark REQUIRED)
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rmpwbc_options benchmark::benchmark ${ARG_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  set_property(GLOBAL APPEND PROPERTY RMPWBC_BENCHMARKS ${name})
endfunction()

include(GoogleTest)

# Every subfolder with a CMakeLists.txt is a test area (model, qp, wbc, ...).
rmpwbc_add_module_folders()

# The list of benchmark executables, for scripts/run-benchmarks.sh.
get_property(_benchmarks GLOBAL PROPERTY RMPWBC_BENCHMARKS)
string(REPLACE ";" "\n" _benchmark_lines "${_benchmarks}")
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/benchmarks.txt CONTENT "${_benchmark_lines}\n")
