# Tests and benchmark of the dense QP solver (firmware/qp).
rmpwbc_add_test(test_qp SOURCES test_qp_random.cpp test_qp_edge.cpp test_qp_shapes.cpp LIBS rmpwbc::qp LABELS qp)
rmpwbc_add_benchmark(bench_qp SOURCES bench_qp.cpp LIBS rmpwbc::qp)
