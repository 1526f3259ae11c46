# Self-collision avoidance alternatives (firmware/collision) and Mini Cheetah's high-speed self-collision scenario.
rmpwbc_add_test(test_collision_math SOURCES test_collision_math.cpp LIBS rmpwbc::self_collision LABELS collision)
rmpwbc_add_test(test_mc_collision_scenario SOURCES test_mc_collision_scenario.cpp LIBS rmpwbc::self_collision
                LABELS collision)
# The tuned comparison: metrics on a synthetic trace; seeds, search, selection, a tiny tuning, parameters.
rmpwbc_add_test(test_mc_collision_metrics SOURCES test_mc_collision_metrics.cpp LIBS rmpwbc::self_collision
                LABELS collision)
rmpwbc_add_test(test_mc_collision_tuning SOURCES test_mc_collision_tuning.cpp LIBS rmpwbc::self_collision
                LABELS collision)
# The scaling measurement over the whole manoeuvre (make bench), and its instruction counts under callgrind
# (scripts/collision-scaling-instructions.sh; a program, not a test: make collision-tune runs it).
rmpwbc_add_benchmark(bench_collision_scaling SOURCES bench_collision_scaling.cpp LIBS rmpwbc::self_collision_scaling)
add_executable(collision_scaling_profile collision_scaling_profile.cpp)
target_link_libraries(collision_scaling_profile PRIVATE rmpwbc::self_collision_scaling)
# mc-sim refuses bad parameters with exit code 2 and a message naming the key, never a crash.
add_test(NAME McSimRefusesBadInput COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_mc_sim_refuses.sh $<TARGET_FILE:mc-sim>)
set_tests_properties(McSimRefusesBadInput PROPERTIES LABELS collision)
