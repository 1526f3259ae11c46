rmpwbc_add_test(test_safety_supervisor SOURCES test_safety_supervisor.cpp LIBS rmpwbc::safety)
rmpwbc_add_test(test_sensor_monitor SOURCES test_sensor_monitor.cpp LIBS rmpwbc::safety)
