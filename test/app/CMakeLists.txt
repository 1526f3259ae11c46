# pat-firmware's pure parts: lifecycle, hold ramp, robot configuration. (The program itself: test/hil.)
rmpwbc_add_test(test_robot_lifecycle SOURCES test_robot_lifecycle.cpp LIBS rmpwbc::app LABELS app)
rmpwbc_add_test(test_overrun_guard SOURCES test_overrun_guard.cpp LIBS rmpwbc::app LABELS app)
# The MPC thread in the closed loop (and ThreadSanitizer's test of the control/MPC hand-off).
rmpwbc_add_test(test_mpc_worker SOURCES test_mpc_worker.cpp
                LIBS rmpwbc::app rmpwbc::locomotion_config rmpwbc::pat_locomotion rmpwbc::sim LABELS app)
# Driving Pat (issue 26): the gamepad's meaning, who commands the velocity, the pad's reader thread on FIFOs, the
# walk command's parsing and the lifecycle's answers.
rmpwbc_add_test(test_teleop SOURCES test_teleop.cpp LIBS rmpwbc::app LABELS app)
# The non-real-time thread answers the operator while the log is behind the ticks.
rmpwbc_add_test(test_nonrealtime_service SOURCES test_nonrealtime_service.cpp LIBS rmpwbc::app LABELS app)
