# Placeholder stand controller for the simulator (until the whole-body controller exists), templated on the
# generated robot model.
add_library(rmpwbc_sim_stand INTERFACE)
add_library(rmpwbc::sim_stand ALIAS rmpwbc_sim_stand)
target_link_libraries(rmpwbc_sim_stand INTERFACE rmpwbc_options rmpwbc::io)
