# Hardware in the loop: the pat-firmware binary against `pat-sim hil`, as separate processes over OS transports.
foreach(scenario stepping push-baseline push-proposed push-no-avoidance missing-motor sigterm stale-motor stale-imu
        stale-mocap bad-frames late-replies imu-checksum imu-frozen mocap-nan config-errors mcap-log mcap-log-full-disk
        all-motors-silent motor-error-code bus-off can-closed joint-full-scale imu-nan encoder-slip torque-limit
        imu-accel-bias overrun bus-off-retry can-closed-sigterm joint-velocity-implausible walk-commands walk-course
        gamepad-course gamepad-release gamepad-unplug gamepad-silent gamepad-garbage gamepad-loss-damp live-view
        simulator-killed)
  add_test(NAME Hil.${scenario}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_scenarios.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${scenario})
  set_tests_properties(Hil.${scenario} PROPERTIES LABELS "hil" TIMEOUT 300)
endforeach()
# Under a sanitizer the firmware runs several times slower than on the robot, so the live view's wall-clock delivery
# (every message at its rate, no record left behind) is checked in the Release build only; the sanitizer build
# checks the same run for memory and undefined-behaviour errors (docs/testing.md, "What skips, where, and why"), and
# the full-disk scenario, whose log writer must keep up with the loop, runs at half real time there.
if(RMPWBC_SANITIZE OR RMPWBC_SANITIZE_THREAD)
  set_tests_properties(Hil.live-view Hil.mcap-log-full-disk PROPERTIES ENVIRONMENT "RMPWBC_SANITIZER_BUILD=1")
endif()
# The soak's short version (make soak is the hour): scripts/soak.sh for 20 s of stepping with the log and a live client.
add_test(NAME Hil.soak-short COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_short.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Hil.soak-short PROPERTIES LABELS "hil" TIMEOUT 180)
if(RMPWBC_SANITIZE OR RMPWBC_SANITIZE_THREAD)
  set_tests_properties(Hil.soak-short PROPERTIES ENVIRONMENT "RMPWBC_SANITIZER_BUILD=1")
endif()
