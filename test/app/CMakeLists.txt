# pat-firmware's pure parts: lifecycle, hold ramp, robot configuration. (The program itself: test/hil.)
rmpwbc_add_test(test_robot_lifecycle SOURCES test_robot_lifecycle.cpp LIBS rmpwbc::app LABELS app)
