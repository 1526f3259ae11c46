# Run logs: the MCAP writer (byte layout, CRC) here; every MCAP file the suite writes is read back by the
# independent reader @mcap/core under node (test_mcap_files_read_back, tools/replay/check_mcap.mjs).
rmpwbc_add_test(test_mcap_writer SOURCES test_mcap_writer.cpp LIBS rmpwbc::log LABELS log)
rmpwbc_add_test(test_log_messages SOURCES test_log_messages.cpp LIBS rmpwbc::log LABELS log)
add_test(NAME test_mcap_read_back COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_read_back.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR})
set_tests_properties(test_mcap_read_back PROPERTIES LABELS log TIMEOUT 60)
# The replay page (tools/replay) in headless Chromium.
add_test(NAME test_replay_page COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_page.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR})
set_tests_properties(test_replay_page PROPERTIES LABELS log TIMEOUT 90)
