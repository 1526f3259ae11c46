# pat-log: run-log tools over the MCAP library (firmware/log/): `recover` a cut or damaged log into a complete,
# indexed one, `info` on what a log holds. For the robot computer and the development machine alike.
find_package(CLI11 CONFIG REQUIRED)
add_executable(pat-log pat_log_main.cpp log_info.cpp)
target_link_libraries(pat-log PRIVATE rmpwbc::log CLI11::CLI11)
