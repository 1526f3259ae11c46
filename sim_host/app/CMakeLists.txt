# The one-line progress display with ETA that long runs (sweeps) print; shared by Pat's and Mini Cheetah's scenarios.
add_library(rmpwbc_progress_line STATIC progress_line.cpp)
target_link_libraries(rmpwbc_progress_line PUBLIC rmpwbc_options)

# Pat's scenarios (a library shared by the pat-sim tool, the tests and the benchmark) and the pat-sim tool.
# pat_push_sweep*: the paper's push-recovery sweep (many push scenarios on worker threads, or branched from saved
# lead-ins in worker processes, resumable and in shards) and its outputs.
add_library(rmpwbc_pat_scenarios STATIC pat_scenarios.cpp pat_locomotion_scenarios.cpp pat_push_sweep.cpp
            pat_push_sweep_branching.cpp pat_push_sweep_command.cpp pat_push_sweep_figures.cpp
            pat_push_sweep_outputs.cpp pat_fault_injection.cpp pat_run_log.cpp)
add_library(rmpwbc::pat_scenarios ALIAS rmpwbc_pat_scenarios)
target_link_libraries(rmpwbc_pat_scenarios PUBLIC rmpwbc::sim rmpwbc::sim_stand rmpwbc::sim_plot rmpwbc::pat_locomotion
                      rmpwbc::locomotion_config rmpwbc::log rmpwbc_progress_line Threads::Threads)
# pat-sim finds Pat's tuned configuration wherever it is started from.
target_compile_definitions(rmpwbc_pat_scenarios PRIVATE
                           RMPWBC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg"
                           RMPWBC_PAT_URDF="${PROJECT_SOURCE_DIR}/codegen/robots/pat.urdf")

# pat-sim: one CLI11 subcommand per scenario, each in its own pat_sim_<name>_command.cpp (pat_sim_commands.hpp).
find_package(CLI11 CONFIG REQUIRED)
add_executable(pat-sim pat_sim_main.cpp pat_sim_cli.cpp pat_sim_locomotion_command.cpp pat_sim_step_command.cpp
               pat_sim_push_command.cpp pat_sim_stand_command.cpp pat_sim_sweep_command.cpp pat_sim_faults_command.cpp
               pat_sim_hil_command.cpp pat_sim_view_command.cpp replay_server.cpp)
target_link_libraries(pat-sim PRIVATE rmpwbc::pat_scenarios rmpwbc::hil CLI11::CLI11)
# pat-sim view serves the replay page this build bundles (tools/replay/CMakeLists.txt).
target_compile_definitions(pat-sim PRIVATE RMPWBC_REPLAY_PAGE="${PROJECT_BINARY_DIR}/replay")

# Mini Cheetah's high-speed self-collision experiment (welded upside down; none / APF / CBF / RMP) and mc-sim.
add_library(rmpwbc_mc_scenarios STATIC mc_collision_scenario.cpp mc_collision_sweep.cpp mc_collision_outputs.cpp
            mc_collision_controller.cpp mc_whole_body_controller.cpp)
add_library(rmpwbc::mc_scenarios ALIAS rmpwbc_mc_scenarios)
target_link_libraries(rmpwbc_mc_scenarios PUBLIC rmpwbc::sim_world rmpwbc::sim_detectors rmpwbc::sim_sensors
                      rmpwbc::sim_plot rmpwbc::collision rmpwbc::model_mini_cheetah rmpwbc_progress_line
                      Threads::Threads)

add_executable(mc-sim mc_sim_main.cpp)
target_link_libraries(mc-sim PRIVATE rmpwbc::mc_scenarios)
# pat-motor-emulator: Pat's emulated motor controllers on a SocketCAN interface (the kernel test bench's motors).
add_library(rmpwbc_motor_emulator_options STATIC motor_emulator_options.cpp imu_pty_streamer.cpp)
add_library(rmpwbc::motor_emulator_options ALIAS rmpwbc_motor_emulator_options)
target_link_libraries(rmpwbc_motor_emulator_options PUBLIC rmpwbc_options rmpwbc::hal_motor rmpwbc::hal_imu)
add_executable(pat-motor-emulator pat_motor_emulator.cpp)
target_link_libraries(pat-motor-emulator PRIVATE rmpwbc::motor_emulator_options rmpwbc::sim_motors
                      rmpwbc::hal_socketcan rmpwbc::hal_rt)
