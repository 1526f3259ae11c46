# Self-collision avoidance alternatives on the whole-body controller: capsule-pair distance tasks, the APF
# repulsion, the exponential CBF rows, and the fixed-base controller that runs none / APF / CBF-QP / RMP.
add_library(rmpwbc_collision INTERFACE)
add_library(rmpwbc::collision ALIAS rmpwbc_collision)
target_link_libraries(rmpwbc_collision INTERFACE rmpwbc_options rmpwbc_geometry rmpwbc_rmp rmpwbc_qp rmpwbc_wbc)
