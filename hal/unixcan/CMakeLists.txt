# CanTransport carrying Linux `struct can_frame` bytes over a UNIX-domain SOCK_SEQPACKET socket: the robot
# program's bus when the motors are simulated by another process on a kernel without CAN.
add_library(rmpwbc_hal_unixcan STATIC unix_can_transport.cpp)
add_library(rmpwbc::hal_unixcan ALIAS rmpwbc_hal_unixcan)
target_link_libraries(rmpwbc_hal_unixcan PUBLIC rmpwbc_options rmpwbc::io rmpwbc::hal_can rmpwbc::hal_socketcan)
