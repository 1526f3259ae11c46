# Footstep planning for the point-foot biped: linear inverted pendulum, time-to-velocity-reversal (TVR) footstep
# planner with stepping-region clamps, and minimum-jerk swing trajectories. Plain structs in and out.
add_library(rmpwbc_planning STATIC tvr_planner.cpp stepping_region.cpp swing_trajectory.cpp)
add_library(rmpwbc::planning ALIAS rmpwbc_planning)
target_link_libraries(rmpwbc_planning PUBLIC rmpwbc_options rmpwbc_gait)
