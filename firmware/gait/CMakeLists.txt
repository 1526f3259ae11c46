# Time-scripted biped gait: phases, contact state, ramped normal-force bounds and the contact schedule over an MPC
# horizon. Plain structs in and out; no clocks (time comes from the tick).
add_library(rmpwbc_gait STATIC gait_scheduler.cpp)
add_library(rmpwbc::gait ALIAS rmpwbc_gait)
target_link_libraries(rmpwbc_gait PUBLIC rmpwbc_options)
