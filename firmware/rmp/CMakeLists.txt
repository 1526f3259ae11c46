# RMPflow: natural-form RMPs, pushforward/pullback/resolve, attractor and capsule-pair collision RMPs.
add_library(rmpwbc_rmp INTERFACE)
add_library(rmpwbc::rmp ALIAS rmpwbc_rmp)
target_link_libraries(rmpwbc_rmp INTERFACE rmpwbc_options rmpwbc_geometry)
