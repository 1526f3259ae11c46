# Run logs in MCAP (https://mcap.dev/spec): a writer of chunked, zstd-compressed, indexed files, a scanner that
# reads cut or damaged files and the recovery built on both (pat-log, tools/pat_log/), the JSON schemas the logs
# use (Foxglove's well-known ones by name, plus the project's own) and builders of their messages. Used by the
# simulator and by pat-firmware's non-real-time thread; never on a control tick (it allocates, compresses and
# does file I/O).
find_package(nlohmann_json 3 REQUIRED)
find_package(zstd CONFIG REQUIRED)  # Debian's libzstd-dev (scripts/install-deps.sh)
add_library(rmpwbc_log STATIC mcap_format.cpp mcap_record_encoding.cpp mcap_compression.cpp mcap_writer.cpp
            mcap_scanner.cpp mcap_recovery.cpp crc32.cpp log_schemas.cpp log_messages.cpp)
add_library(rmpwbc::log ALIAS rmpwbc_log)
target_link_libraries(rmpwbc_log PUBLIC rmpwbc_options nlohmann_json::nlohmann_json PRIVATE zstd::libzstd_shared)
