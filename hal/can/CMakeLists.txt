# CAN frames, the transport interface and the deterministic in-process bus used by the simulator.
add_library(rmpwbc_hal_can STATIC in_process_bus.cpp can_status.cpp candump_format.cpp candump_log_writer.cpp)
add_library(rmpwbc::hal_can ALIAS rmpwbc_hal_can)
target_link_libraries(rmpwbc_hal_can PUBLIC rmpwbc_options rmpwbc::io)
