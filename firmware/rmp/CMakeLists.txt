# RMPflow: natural-form RMPs, pushforward/pullback/resolve, attractor and capsule-pair collision RMPs. Templates in
# headers; the one source file compiles the pseudo-inverse once for the controllers' matrix types.
add_library(rmpwbc_rmp STATIC symmetric_pseudo_inverse.cpp)
add_library(rmpwbc::rmp ALIAS rmpwbc_rmp)
target_link_libraries(rmpwbc_rmp PUBLIC rmpwbc_options rmpwbc_geometry)
