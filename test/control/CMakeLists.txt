# Closed loop against the ODE simulation: 10 s of stepping in place, and a zero-allocation tick.
rmpwbc_add_test(test_locomotion_controller SOURCES test_locomotion_controller.cpp
                LIBS rmpwbc::locomotion_config rmpwbc::model_pat rmpwbc::sim LABELS control)
# Development probe (not a test): prints a trace of a run; see locomotion_probe.cpp for its arguments.
add_executable(locomotion_probe locomotion_probe.cpp)
target_link_libraries(locomotion_probe PRIVATE rmpwbc::locomotion_config rmpwbc::model_pat rmpwbc::sim)
# The paper's Fig. 4(b) push in closed loop: baseline falls, no-avoidance collides, proposed crosses safely.
rmpwbc_add_test(test_push_recovery SOURCES test_push_recovery.cpp LIBS rmpwbc::pat_scenarios LABELS control)
# The push-recovery sweep (pat-sim sweep) on a tiny grid: thread-count independence, Table I ratios, bad specs.
rmpwbc_add_test(test_push_sweep SOURCES test_push_sweep.cpp LIBS rmpwbc::pat_scenarios LABELS control)
# Real-time factor of the full stack (make bench).
rmpwbc_add_benchmark(bench_locomotion SOURCES bench_locomotion.cpp LIBS rmpwbc::pat_scenarios)
