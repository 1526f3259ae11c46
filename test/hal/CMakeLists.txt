# HAL tests: CAN transport and in-process bus, MIT-mode codec, joint mapping, SocketCAN, real-time, parsers.
rmpwbc_add_test(test_hal_can SOURCES test_can_bus.cpp LIBS rmpwbc::hal_can LABELS hal)
rmpwbc_add_test(test_mit_protocol SOURCES test_mit_protocol.cpp test_joint_mapping.cpp LIBS rmpwbc::hal_motor
                LABELS hal)
rmpwbc_add_test(test_socketcan SOURCES test_socketcan.cpp test_socketcan_vcan.cpp test_can_error_frame.cpp LIBS rmpwbc::hal_socketcan LABELS hal)
rmpwbc_add_test(test_rt SOURCES test_rt.cpp LIBS rmpwbc::hal_rt rmpwbc::loop_runner LABELS hal)
rmpwbc_add_test(test_parsers SOURCES test_parsers.cpp LIBS rmpwbc::hal_imu rmpwbc::hal_mocap LABELS hal)
rmpwbc_add_test(test_candump_log SOURCES test_candump_log.cpp LIBS rmpwbc::hal_can rmpwbc::hal_motor rmpwbc::sim_motors
                LABELS hal)
rmpwbc_add_test(test_process_transports SOURCES test_process_transports.cpp
                LIBS rmpwbc::hal_unixcan rmpwbc::hal_imu rmpwbc::hal_mocap rmpwbc::hal_rt LABELS hal)
# The gamepad reader (hal/gamepad/): event streams, garbage and resynchronisation, pipes and socketpairs as pads,
# a flood in bounded polls, discovery.
rmpwbc_add_test(test_gamepad SOURCES test_gamepad_stream.cpp test_gamepad_reader.cpp LIBS rmpwbc::hal_gamepad
                LABELS hal)
# A virtual gamepad through /dev/uinput for the kernel test bench (scripts/kernel-test/steps/60-gamepad.sh).
add_executable(uinput_gamepad uinput_gamepad.cpp)
target_link_libraries(uinput_gamepad PRIVATE rmpwbc_options rmpwbc::hal_gamepad)
