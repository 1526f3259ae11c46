# The project's UDP motion-capture packet: encoder, validating parser and sequence tracking.
add_library(rmpwbc_hal_mocap STATIC mocap_packet.cpp udp_mocap_port.cpp)
add_library(rmpwbc::hal_mocap ALIAS rmpwbc_hal_mocap)
target_link_libraries(rmpwbc_hal_mocap PUBLIC rmpwbc_options rmpwbc::io)
