# The frames exchanged between the controller and whatever drives it (HAL on the robot, the simulator on the host).
add_library(rmpwbc_io INTERFACE)
add_library(rmpwbc::io ALIAS rmpwbc_io)
target_link_libraries(rmpwbc_io INTERFACE rmpwbc_options)
