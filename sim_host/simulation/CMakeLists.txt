# The lockstep simulation (controller via the firmware loop runner, actuation through the HAL MotorBus and the
# emulated motors or the direct-torque path, ODE world, sensors, detectors) and its run recorder.
add_library(rmpwbc_sim STATIC run_recorder.cpp)
add_library(rmpwbc::sim ALIAS rmpwbc_sim)
target_link_libraries(rmpwbc_sim PUBLIC rmpwbc_options rmpwbc::sim_world rmpwbc::sim_sensors rmpwbc::sim_detectors
                      rmpwbc::sim_motors rmpwbc::hal_motor rmpwbc::hal_can rmpwbc::hal_imu rmpwbc::loop_runner rmpwbc::io)
