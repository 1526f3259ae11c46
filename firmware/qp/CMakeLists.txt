# Dense strictly convex QP solver (dual active set, Goldfarb-Idnani family). Header-only, templated on the
# maximum problem dimensions so every byte of workspace lives inside the solver object.
add_library(rmpwbc_qp INTERFACE)
add_library(rmpwbc::qp ALIAS rmpwbc_qp)
target_link_libraries(rmpwbc_qp INTERFACE rmpwbc_options)
# The MPC-sized problem (A_in of 240 x 120 doubles = 225 KiB) is a fixed-size Eigen object larger than Eigen's
# default 128 KiB guard; the guard is raised project-wide in rmpwbc_options (top-level CMakeLists.txt).
