rmpwbc_add_test(test_convex_mpc SOURCES test_convex_mpc.cpp LIBS rmpwbc::mpc rmpwbc::planning LABELS mpc)
rmpwbc_add_benchmark(bench_convex_mpc SOURCES bench_convex_mpc.cpp LIBS rmpwbc::mpc rmpwbc::planning)
