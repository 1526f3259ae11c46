# The one-line progress display with ETA that long runs (sweeps) print; shared by Pat's and Mini Cheetah's experiments.
add_library(rmpwbc_progress_line STATIC progress_line.cpp)
add_library(rmpwbc::progress_line ALIAS rmpwbc_progress_line)
target_link_libraries(rmpwbc_progress_line PUBLIC rmpwbc_options)
