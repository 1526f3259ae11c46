# MicroStrain MIP (3DM-GX5 family) IMU packet parser, the IMU-data subset the estimator needs.
add_library(rmpwbc_hal_imu STATIC mip_imu_parser.cpp serial_imu_port.cpp)
add_library(rmpwbc::hal_imu ALIAS rmpwbc_hal_imu)
target_link_libraries(rmpwbc_hal_imu PUBLIC rmpwbc_options rmpwbc::io)
