# A tiny SVG line-plot writer (no Python dependency for the figures).
add_library(rmpwbc_sim_plot STATIC svg_plot.cpp)
add_library(rmpwbc::sim_plot ALIAS rmpwbc_sim_plot)
target_link_libraries(rmpwbc_sim_plot PUBLIC rmpwbc_options)
