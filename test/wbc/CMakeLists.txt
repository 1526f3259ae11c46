rmpwbc_add_test(test_wbc_math SOURCES test_hierarchy.cpp test_projected_pullback.cpp test_wbic.cpp
                LIBS rmpwbc::wbc LABELS wbc)
rmpwbc_add_test(test_wbc_pat SOURCES test_wbc_pat.cpp LIBS rmpwbc::pat_whole_body_controller LABELS wbc)
rmpwbc_add_benchmark(bench_wbc SOURCES bench_wbc.cpp LIBS rmpwbc::pat_whole_body_controller)
