# Convex MPC on a single rigid body with point-foot forces (Di Carlo et al. 2018 style), condensed, with the forces
# of feet in swing eliminated. Header-only (templated on the horizon length).
add_library(rmpwbc_mpc INTERFACE)
add_library(rmpwbc::mpc ALIAS rmpwbc_mpc)
target_link_libraries(rmpwbc_mpc INTERFACE rmpwbc_options rmpwbc::qp rmpwbc_gait)
