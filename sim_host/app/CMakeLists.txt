# Pat's scenarios (a library shared by the pat-sim tool, the tests and the benchmark) and the pat-sim tool.
# pat_push_sweep*: the paper's push-recovery sweep (many push scenarios on worker threads) and its outputs.
add_library(rmpwbc_pat_scenarios STATIC pat_scenarios.cpp pat_locomotion_scenarios.cpp pat_push_sweep.cpp
            pat_push_sweep_outputs.cpp progress_line.cpp pat_fault_injection.cpp)
add_library(rmpwbc::pat_scenarios ALIAS rmpwbc_pat_scenarios)
target_link_libraries(rmpwbc_pat_scenarios PUBLIC rmpwbc::sim rmpwbc::sim_stand rmpwbc::sim_plot rmpwbc::model_pat
                      rmpwbc::locomotion_config Threads::Threads)
# pat-sim finds Pat's tuned configuration wherever it is started from.
target_compile_definitions(rmpwbc_pat_scenarios PRIVATE
                           RMPWBC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg")

# pat-sim: one CLI11 subcommand per scenario, each in its own pat_sim_<name>_command.cpp (pat_sim_commands.hpp).
find_package(CLI11 CONFIG REQUIRED)
add_executable(pat-sim pat_sim_main.cpp pat_sim_cli.cpp pat_sim_locomotion_command.cpp pat_sim_step_command.cpp
               pat_sim_push_command.cpp pat_sim_stand_command.cpp pat_sim_sweep_command.cpp pat_sim_faults_command.cpp
               pat_sim_hil_command.cpp)
target_link_libraries(pat-sim PRIVATE rmpwbc::pat_scenarios rmpwbc::hil CLI11::CLI11)
