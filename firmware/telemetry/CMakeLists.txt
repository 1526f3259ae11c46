# Live telemetry: a Foxglove WebSocket server (https://github.com/foxglove/ws-protocol, subprotocol
# foxglove.websocket.v1, also foxglove.sdk.v1) that streams the run logs' channels (firmware/log's schemas and
# message builders) to Foxglove while the robot or the simulator runs. The WebSocket and HTTP layers are
# Boost.Beast's (Debian's libboost-dev 1.74, header-only; scripts/install-deps.sh); this folder holds the protocol's
# messages, the bounded per-client queues, the per-channel rates and the server with its own thread and io_context.
# Non-real-time code (allocates, uses sockets and a thread): pat-firmware runs it beside its non-real-time thread,
# pat-sim beside the simulation; the control tick never calls it.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(rmpwbc_telemetry STATIC foxglove_protocol.cpp send_queue.cpp listen_address.cpp telemetry_status.cpp
            client_session.cpp telemetry_server.cpp asio_beast_implementation.cpp)
add_library(rmpwbc::telemetry ALIAS rmpwbc_telemetry)
target_link_libraries(rmpwbc_telemetry PUBLIC rmpwbc_options Boost::headers nlohmann_json::nlohmann_json
                      Threads::Threads)
# Asio without its deprecated interfaces (io_service, ...); Asio and Beast compiled once, in
# asio_beast_implementation.cpp (the only file where GCC 12's false -Wnull-dereference in Asio's scheduler is off).
target_compile_definitions(rmpwbc_telemetry PUBLIC BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW
                           BOOST_ASIO_SEPARATE_COMPILATION BOOST_BEAST_SEPARATE_COMPILATION)
set_source_files_properties(asio_beast_implementation.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>")
