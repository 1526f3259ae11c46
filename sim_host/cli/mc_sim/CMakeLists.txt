# mc-sim: Mini Cheetah's high-speed self-collision experiment (experiments/self_collision/).
add_executable(mc-sim main.cpp)
target_link_libraries(mc-sim PRIVATE rmpwbc::self_collision rmpwbc::self_collision_scaling)
