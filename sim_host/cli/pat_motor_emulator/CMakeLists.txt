# pat-motor-emulator: Pat's emulated motor controllers on a SocketCAN interface (the kernel test bench's motors),
# with an optional IMU on a pseudo-terminal.
add_library(rmpwbc_motor_emulator_options STATIC motor_emulator_options.cpp imu_pty_streamer.cpp)
add_library(rmpwbc::motor_emulator_options ALIAS rmpwbc_motor_emulator_options)
target_link_libraries(rmpwbc_motor_emulator_options PUBLIC rmpwbc_options rmpwbc::hal_motor rmpwbc::hal_imu)
add_executable(pat-motor-emulator main.cpp)
target_link_libraries(pat-motor-emulator PRIVATE rmpwbc::motor_emulator_options rmpwbc::sim_motors
                      rmpwbc::hal_socketcan rmpwbc::hal_rt)
