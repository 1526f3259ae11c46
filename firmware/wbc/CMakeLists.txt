# Whole-body control: task hierarchy by null-space projection, RMPflow root pullback projected into the
# hierarchy's null space, WBIC QP and inverse dynamics, kinematics-level WBC, and the per-tick controller.
add_library(rmpwbc_wbc INTERFACE)
add_library(rmpwbc::wbc ALIAS rmpwbc_wbc)
target_link_libraries(rmpwbc_wbc INTERFACE rmpwbc_options rmpwbc_geometry rmpwbc_rmp rmpwbc_qp)
