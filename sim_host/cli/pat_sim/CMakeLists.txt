# pat-sim: one CLI11 subcommand per file (<name>_command.cpp, registered in main.cpp through commands.hpp);
# locomotion_options.cpp holds the options step and push share, cli_options.cpp the strict number parsing.
find_package(CLI11 CONFIG REQUIRED)
add_executable(pat-sim main.cpp cli_options.cpp locomotion_options.cpp step_command.cpp walk_command.cpp push_command.cpp
               stand_command.cpp sweep_command.cpp faults_command.cpp hil_command.cpp view_command.cpp
               replay_server.cpp live_view.cpp)
target_link_libraries(pat-sim PRIVATE rmpwbc::pat_scenarios rmpwbc::push_recovery rmpwbc::fault_injection
                      rmpwbc::hil CLI11::CLI11)
# pat-sim view serves the replay page this build bundles (tools/replay/CMakeLists.txt).
target_compile_definitions(pat-sim PRIVATE RMPWBC_REPLAY_PAGE="${PROJECT_BINARY_DIR}/replay")
