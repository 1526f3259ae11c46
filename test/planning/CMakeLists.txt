rmpwbc_add_test(test_swing_trajectory SOURCES test_swing_trajectory.cpp LIBS rmpwbc::planning LABELS planning)
rmpwbc_add_test(test_tvr_planner SOURCES test_tvr_planner.cpp LIBS rmpwbc::planning LABELS planning)
rmpwbc_add_benchmark(bench_tvr_planner SOURCES bench_tvr_planner.cpp LIBS rmpwbc::planning)
