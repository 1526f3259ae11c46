# Tiny SVG writers (no Python dependency for the figures): time series (svg_plot) and x-y panels (svg_scatter).
add_library(rmpwbc_sim_plot STATIC svg_plot.cpp svg_scatter.cpp)
add_library(rmpwbc::sim_plot ALIAS rmpwbc_sim_plot)
target_link_libraries(rmpwbc_sim_plot PUBLIC rmpwbc_options)
