# The control loop runner (header-only): read sensors -> controller.update -> write commands, once per tick.
add_library(rmpwbc_loop_runner INTERFACE)
add_library(rmpwbc::loop_runner ALIAS rmpwbc_loop_runner)
target_link_libraries(rmpwbc_loop_runner INTERFACE rmpwbc_options rmpwbc::io)

# The biped locomotion controller (header-only): estimator, gait, TVR, swing, MPC, whole-body control, safety.
add_library(rmpwbc_locomotion INTERFACE)
add_library(rmpwbc::locomotion ALIAS rmpwbc_locomotion)
target_link_libraries(rmpwbc_locomotion INTERFACE rmpwbc_options rmpwbc::io rmpwbc::estimation rmpwbc::safety
                      rmpwbc::gait rmpwbc::planning rmpwbc::mpc rmpwbc::wbc rmpwbc::velocity_command)

# Pat's whole-body controller and locomotion controller, each instantiated once (their headers say why).
add_library(rmpwbc_pat_whole_body_controller STATIC pat_whole_body_controller.cpp)
add_library(rmpwbc::pat_whole_body_controller ALIAS rmpwbc_pat_whole_body_controller)
target_link_libraries(rmpwbc_pat_whole_body_controller PUBLIC rmpwbc::wbc rmpwbc::model_pat)
add_library(rmpwbc_pat_locomotion STATIC pat_locomotion_controller.cpp)
add_library(rmpwbc::pat_locomotion ALIAS rmpwbc_pat_locomotion)
target_link_libraries(rmpwbc_pat_locomotion PUBLIC rmpwbc::locomotion rmpwbc::model_pat rmpwbc::pat_whole_body_controller)

# Start-up: LocomotionConfig from a configuration file.
add_library(rmpwbc_locomotion_config STATIC locomotion_config_file.cpp)
add_library(rmpwbc::locomotion_config ALIAS rmpwbc_locomotion_config)
target_link_libraries(rmpwbc_locomotion_config PUBLIC rmpwbc::locomotion rmpwbc::config)

# The operator's walking command shaped for the controller (deadband, limits, timeout, rate limit): pure, per tick.
add_library(rmpwbc_velocity_command STATIC velocity_command.cpp)
add_library(rmpwbc::velocity_command ALIAS rmpwbc_velocity_command)
target_link_libraries(rmpwbc_velocity_command PUBLIC rmpwbc_options)
