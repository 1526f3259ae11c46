# The MIT-mode motor protocol (codec, motor ranges), Pat's joint mapping and the MotorBus driver.
add_library(rmpwbc_hal_motor STATIC mit_protocol.cpp motor_spec.cpp joint_mapping.cpp)
add_library(rmpwbc::hal_motor ALIAS rmpwbc_hal_motor)
target_link_libraries(rmpwbc_hal_motor PUBLIC rmpwbc_options rmpwbc::io rmpwbc::hal_can)
