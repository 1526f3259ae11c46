# Emulated motor controllers, the MotorBus driver against them, and the loop runner driving both.
rmpwbc_add_test(test_emulated_motor SOURCES test_emulated_motor.cpp LIBS rmpwbc::sim_motors LABELS motors)
rmpwbc_add_test(test_motor_bus SOURCES test_motor_bus.cpp LIBS rmpwbc::sim_motors rmpwbc::hal_motor LABELS motors)
rmpwbc_add_test(test_loop_runner SOURCES test_loop_runner.cpp LIBS rmpwbc::loop_runner rmpwbc::sim_motors
                LABELS motors)
rmpwbc_add_benchmark(bench_motor_bus SOURCES bench_motor_bus.cpp LIBS rmpwbc::sim_motors rmpwbc::hal_motor)
rmpwbc_add_test(test_motor_emulator SOURCES test_motor_emulator.cpp
                LIBS rmpwbc::sim_motors rmpwbc::hal_motor rmpwbc::hal_imu rmpwbc::motor_emulator_options
                LABELS motors)
rmpwbc_add_test(test_safe_off_recovery SOURCES test_safe_off_recovery.cpp LIBS rmpwbc::sim_motors rmpwbc::hal_motor
                LABELS motors)
