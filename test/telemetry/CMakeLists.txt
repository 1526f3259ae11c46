# The live view's server (firmware/telemetry/): the Foxglove protocol's messages and requests, the per-channel rate,
# the bounded client queue, listen addresses, and the server itself in-process against Beast clients (admission,
# subscriptions, a client that stops reading, shutdown). The live view end to end, with Foxglove's own client
# library: test/log (pat-sim --live) and test/hil (pat-firmware, Hil.live-view).
rmpwbc_add_test(test_foxglove_protocol SOURCES test_foxglove_protocol.cpp LIBS rmpwbc::telemetry LABELS log)
rmpwbc_add_test(test_telemetry_parts SOURCES test_telemetry_parts.cpp LIBS rmpwbc::telemetry LABELS log)
rmpwbc_add_test(test_telemetry_server SOURCES test_telemetry_server.cpp LIBS rmpwbc::telemetry LABELS log)
