# Pat's closed-loop runs in the ODE world: stepping in place and a push under the full controller
# (pat_locomotion_scenario), the placeholder stand (pat_stand_scenario), the run's messages (pat_run_messages), its
# MCAP log (pat_run_log) and its live view's source (pat_run_live_source, for firmware/telemetry's server).
# Every experiment and the pat-sim tool build on these.
add_library(rmpwbc_pat_scenarios STATIC pat_stand_scenario.cpp pat_locomotion_scenario.cpp pat_run_messages.cpp
            pat_run_log.cpp pat_run_live_source.cpp pat_step_report.cpp pat_velocity_tracking.cpp pat_walk_path.cpp
            walk_profile.cpp)
add_library(rmpwbc::pat_scenarios ALIAS rmpwbc_pat_scenarios)
target_link_libraries(rmpwbc_pat_scenarios PUBLIC rmpwbc::sim rmpwbc::sim_stand rmpwbc::sim_plot rmpwbc::pat_locomotion
                      rmpwbc::locomotion_config rmpwbc::log rmpwbc::telemetry)
# The runs find Pat's tuned configuration and description wherever they are started from.
target_compile_definitions(rmpwbc_pat_scenarios PRIVATE
                           RMPWBC_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg"
                           RMPWBC_PAT_URDF="${PROJECT_SOURCE_DIR}/codegen/robots/pat.urdf")
