# Collision geometry: closest points between segments, capsule distance with witness points and normal.
add_library(rmpwbc_geometry INTERFACE)
add_library(rmpwbc::geometry ALIAS rmpwbc_geometry)
target_link_libraries(rmpwbc_geometry INTERFACE rmpwbc_options)
