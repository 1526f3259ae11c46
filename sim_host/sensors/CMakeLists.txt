# Sensor emulators: IMU, motion capture, joint encoders; seeded noise, biases, fixed-size latency lines.
add_library(rmpwbc_sim_sensors STATIC imu_emulator.cpp mocap_emulator.cpp)
add_library(rmpwbc::sim_sensors ALIAS rmpwbc_sim_sensors)
target_link_libraries(rmpwbc_sim_sensors PUBLIC rmpwbc_options rmpwbc::io)
