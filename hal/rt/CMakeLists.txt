# Real-time thread set-up for the robot, the periodic tick and execution-time statistics.
add_library(rmpwbc_hal_rt STATIC realtime_setup.cpp periodic_timer.cpp nonrealtime_thread.cpp)
add_library(rmpwbc::hal_rt ALIAS rmpwbc_hal_rt)
target_link_libraries(rmpwbc_hal_rt PUBLIC rmpwbc_options rmpwbc::io Threads::Threads)
