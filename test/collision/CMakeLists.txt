# Self-collision avoidance alternatives (firmware/collision) and Mini Cheetah's high-speed self-collision scenario.
rmpwbc_add_test(test_collision_math SOURCES test_collision_math.cpp LIBS rmpwbc::self_collision LABELS collision)
rmpwbc_add_test(test_mc_collision_scenario SOURCES test_mc_collision_scenario.cpp LIBS rmpwbc::self_collision
                LABELS collision)
rmpwbc_add_benchmark(bench_collision_scaling SOURCES bench_collision_scaling.cpp LIBS rmpwbc::self_collision)
