# pat-firmware, the program that runs Pat on its computer, and pat-ctl, the operator's client. This is the one
# part of firmware/ that may use hal/ (sockets, threads, files, clocks); the controller it runs is the same code
# the simulator drives.
add_library(rmpwbc_app STATIC robot_config.cpp operator_channel.cpp nonrealtime_service.cpp pat_robot.cpp
            firmware_messages.cpp firmware_run_log.cpp firmware_live_source.cpp gamepad_service.cpp gamepad_teleop.cpp
            velocity_command_source.cpp)
add_library(rmpwbc::app ALIAS rmpwbc_app)
target_link_libraries(rmpwbc_app PUBLIC rmpwbc_options rmpwbc::pat_locomotion rmpwbc::locomotion_config
                      rmpwbc::model_pat rmpwbc::hal_motor rmpwbc::hal_socketcan rmpwbc::hal_unixcan rmpwbc::hal_imu
                      rmpwbc::hal_mocap rmpwbc::hal_rt rmpwbc::hal_alloc rmpwbc::log rmpwbc::telemetry
                      rmpwbc::hal_gamepad rmpwbc::velocity_command Threads::Threads)

add_executable(pat-firmware pat_firmware_main.cpp)
target_link_libraries(pat-firmware PRIVATE rmpwbc::app)

add_executable(pat-ctl pat_ctl_main.cpp)
target_link_libraries(pat-ctl PRIVATE rmpwbc_options)
target_sources(pat-ctl PRIVATE operator_channel.cpp)
