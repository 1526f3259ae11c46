rmpwbc_add_test(test_safety_supervisor SOURCES test_safety_supervisor.cpp LIBS rmpwbc::safety)
