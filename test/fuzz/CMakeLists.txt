# Fuzz targets (test/fuzz/fuzz_*.cpp, libFuzzer's LLVMFuzzerTestOneInput). `make fuzz` builds them with clang and
# libFuzzer (scripts/fuzz.sh, build-fuzz/); here, in the normal GCC build, each is linked with a replay driver and
# its corpus test/fuzz/corpus/<target>/ (seeds plus every input a fuzz run kept, crashes included) is replayed by
# ctest (FuzzCorpus.<target>): a crash found once stays a regression test.
set(_fuzz_libs_mit_motor_bus rmpwbc::hal_motor rmpwbc::hal_can)
set(_fuzz_libs_mip_imu rmpwbc::hal_imu)
set(_fuzz_libs_mocap_packet rmpwbc::hal_mocap)
set(_fuzz_libs_config_file rmpwbc::config rmpwbc::locomotion_config)
set(_fuzz_libs_urdf_parser rmpwbc::urdf)
set(_fuzz_libs_model_eval rmpwbc::model_eval_input rmpwbc::model_pat rmpwbc::model_mini_cheetah)
set(_fuzz_libs_mcap_scanner rmpwbc::log)
set(_fuzz_libs_gamepad_stream rmpwbc::hal_gamepad)
foreach(_target mit_motor_bus mip_imu mocap_packet config_file urdf_parser model_eval mcap_scanner gamepad_stream)
  add_executable(fuzz_replay_${_target} fuzz_${_target}.cpp fuzz_replay_main.cpp)
  target_link_libraries(fuzz_replay_${_target} PRIVATE rmpwbc_options ${_fuzz_libs_${_target}})
  add_test(NAME FuzzCorpus.${_target}
           COMMAND fuzz_replay_${_target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_target})
  set_tests_properties(FuzzCorpus.${_target} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
