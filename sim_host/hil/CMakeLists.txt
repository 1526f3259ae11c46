# Hardware in the loop: Pat's ODE world served to an external pat-firmware over the robot's transports (CAN on a
# UNIX-domain socket, MIP IMU bytes on a pseudo-terminal, mocap UDP), `pat-sim hil`.
add_library(rmpwbc_hil STATIC pat_hil_server.cpp pat_hil_command.cpp hil_operator_script.cpp hil_gamepad_fifo.cpp)
add_library(rmpwbc::hil ALIAS rmpwbc_hil)
target_link_libraries(rmpwbc_hil PUBLIC rmpwbc::sim rmpwbc::model_pat rmpwbc::hal_unixcan rmpwbc::hal_imu
                      rmpwbc::hal_mocap rmpwbc::app rmpwbc::hal_gamepad)
