# The control loop runner (header-only): read sensors -> controller.update -> write commands, once per tick.
add_library(rmpwbc_loop_runner INTERFACE)
add_library(rmpwbc::loop_runner ALIAS rmpwbc_loop_runner)
target_link_libraries(rmpwbc_loop_runner INTERFACE rmpwbc_options rmpwbc::io)
