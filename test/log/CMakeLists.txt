# Run logs: the MCAP writer (byte layout against an independent reading of the specification, CRC, chunking, a
# full disk) and the recovery of cut and damaged files here; every MCAP file the suite writes is read back by the
# independent reader @mcap/core under node (test_mcap_read_back, test_mcap_recover; tools/replay/check_mcap.mjs).
find_package(zstd CONFIG REQUIRED)
rmpwbc_add_test(test_mcap_writer SOURCES test_mcap_writer.cpp mcap_layout_check.cpp
                LIBS rmpwbc::log zstd::libzstd_shared LABELS log)
rmpwbc_add_test(test_mcap_recovery SOURCES test_mcap_recovery.cpp mcap_layout_check.cpp
                LIBS rmpwbc::log zstd::libzstd_shared LABELS log)
rmpwbc_add_test(test_log_messages SOURCES test_log_messages.cpp LIBS rmpwbc::log LABELS log)
add_test(NAME test_mcap_read_back COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_read_back.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR})
set_tests_properties(test_mcap_read_back PROPERTIES LABELS log TIMEOUT 60)
# Cut, killed and full-disk logs, and pat-log recover / info, read back by @mcap/core.
add_test(NAME test_mcap_recover COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_recover.sh $<TARGET_FILE:pat-sim>
         $<TARGET_FILE:pat-log> ${PROJECT_SOURCE_DIR})
# 73-81 s alone on a 2-core machine (check_cuts.mjs reads 50 cut files back): the timeout leaves room for a loaded one.
set_tests_properties(test_mcap_recover PROPERTIES LABELS log TIMEOUT 300)
# pat-sim's live view (step --live) with Foxglove's client library and the bad clients (tools/replay/check_live.mjs).
add_test(NAME test_live_view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_view.sh $<TARGET_FILE:pat-sim>
         ${PROJECT_SOURCE_DIR})
# 35 s of real time, then check_mcap.mjs validates the run's 126,000 logged messages against their schemas (78 s
# alone on a 2-core machine): 109-111 s in all, which a 120 s timeout failed whenever another test ran beside it.
set_tests_properties(test_live_view PROPERTIES LABELS log TIMEOUT 300)
# The replay page (tools/replay) in headless Chromium.
add_test(NAME test_replay_page COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_page.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR})
set_tests_properties(test_replay_page PROPERTIES LABELS log TIMEOUT 90)
