# Convex MPC on a single rigid body with point-foot forces (Di Carlo et al. 2018 style), condensed, with the forces
# of feet in swing eliminated. Templated on the horizon length; the one source file compiles the default horizon.
add_library(rmpwbc_mpc STATIC convex_mpc.cpp)
add_library(rmpwbc::mpc ALIAS rmpwbc_mpc)
target_link_libraries(rmpwbc_mpc PUBLIC rmpwbc_options rmpwbc::qp rmpwbc_gait)
