# Emulated MIT-mode motor controllers on the in-process CAN bus (uses hal/ and firmware/io only; no ODE).
add_library(rmpwbc_sim_motors STATIC emulated_motor.cpp)
add_library(rmpwbc::sim_motors ALIAS rmpwbc_sim_motors)
target_link_libraries(rmpwbc_sim_motors PUBLIC rmpwbc_options rmpwbc::io rmpwbc::hal_can rmpwbc::hal_motor)
