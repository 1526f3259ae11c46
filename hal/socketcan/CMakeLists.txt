# CanTransport over a Linux raw CAN socket (SocketCAN).
add_library(rmpwbc_hal_socketcan STATIC socketcan_transport.cpp can_error_frame.cpp)
add_library(rmpwbc::hal_socketcan ALIAS rmpwbc_hal_socketcan)
target_link_libraries(rmpwbc_hal_socketcan PUBLIC rmpwbc_options rmpwbc::io rmpwbc::hal_can)
