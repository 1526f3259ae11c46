# Run logs in MCAP (https://mcap.dev/spec): a small writer of the unchunked format with a summary section, the JSON
# schemas the logs use (Foxglove's well-known ones by name, plus the project's own) and builders of their messages.
# Used by the simulator and by pat-firmware's non-real-time thread; never on a control tick (it allocates and does
# file I/O).
find_package(nlohmann_json 3 REQUIRED)
add_library(rmpwbc_log STATIC mcap_writer.cpp crc32.cpp log_schemas.cpp log_messages.cpp)
add_library(rmpwbc::log ALIAS rmpwbc_log)
target_link_libraries(rmpwbc_log PUBLIC rmpwbc_options nlohmann_json::nlohmann_json)
