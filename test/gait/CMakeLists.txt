rmpwbc_add_test(test_gait_scheduler SOURCES test_gait_scheduler.cpp LIBS rmpwbc::gait LABELS gait)
