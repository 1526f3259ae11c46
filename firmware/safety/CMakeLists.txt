add_library(rmpwbc_safety INTERFACE)
add_library(rmpwbc::safety ALIAS rmpwbc_safety)
target_link_libraries(rmpwbc_safety INTERFACE rmpwbc_options rmpwbc::io)
