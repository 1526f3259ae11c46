# Pat's scenarios (a library shared by the pat-sim tool, the tests and the benchmark) and the pat-sim tool.
add_library(rmpwbc_pat_scenarios STATIC pat_scenarios.cpp pat_locomotion_scenarios.cpp)
add_library(rmpwbc::pat_scenarios ALIAS rmpwbc_pat_scenarios)
target_link_libraries(rmpwbc_pat_scenarios PUBLIC rmpwbc::sim rmpwbc::sim_stand rmpwbc::sim_plot rmpwbc::model_pat
                      rmpwbc::locomotion_config)
# pat-sim finds Pat's tuned configuration wherever it is started from.
target_compile_definitions(rmpwbc_pat_scenarios PRIVATE
                           RMPWBC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg")

add_executable(pat-sim pat_sim_main.cpp)
target_link_libraries(pat-sim PRIVATE rmpwbc::pat_scenarios)
