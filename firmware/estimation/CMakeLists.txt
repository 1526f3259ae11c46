add_library(rmpwbc_estimation INTERFACE)
add_library(rmpwbc::estimation ALIAS rmpwbc_estimation)
target_link_libraries(rmpwbc_estimation INTERFACE rmpwbc_options rmpwbc::io)
