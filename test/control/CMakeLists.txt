# Closed loop against the ODE simulation: 10 s of stepping in place, and a zero-allocation tick.
rmpwbc_add_test(test_locomotion_controller SOURCES test_locomotion_controller.cpp
                LIBS rmpwbc::locomotion_config rmpwbc::pat_locomotion rmpwbc::sim LABELS control)
# Development probe (not a test): prints a trace of a run; see locomotion_probe.cpp for its arguments.
add_executable(locomotion_probe locomotion_probe.cpp)
target_link_libraries(locomotion_probe PRIVATE rmpwbc::locomotion_config rmpwbc::pat_locomotion rmpwbc::sim)
# The paper's Fig. 4(b) push in closed loop: baseline falls, no-avoidance collides, proposed crosses safely.
rmpwbc_add_test(test_push_recovery SOURCES test_push_recovery.cpp LIBS rmpwbc::push_recovery LABELS control)
# The push-recovery sweep (pat-sim sweep) on a tiny grid: thread-count independence, Table I ratios, bad specs.
rmpwbc_add_test(test_push_sweep SOURCES test_push_sweep.cpp LIBS rmpwbc::push_recovery LABELS control)
# Disturbance replanning of the footstep and the step report, closed loop on pat.cfg (training seeds).
rmpwbc_add_test(test_footstep_replanning SOURCES test_footstep_replanning.cpp LIBS rmpwbc::pat_scenarios
                LABELS control)
# Real-time factor of the full stack (make bench).
rmpwbc_add_benchmark(bench_locomotion SOURCES bench_locomotion.cpp LIBS rmpwbc::pat_scenarios)
# pat-sim sweep's progress output (terminal and log styles).
rmpwbc_add_test(test_progress_line SOURCES test_progress_line.cpp LIBS rmpwbc::progress_line LABELS control)
# The tick's instruction budget under callgrind (Release builds with valgrind only: sanitizers and Debug code
# execute different instructions). Budgets and how they were set: firmware/control/README.md ("Instruction budget").
add_executable(tick_instruction_profile tick_instruction_profile.cpp)
target_link_libraries(tick_instruction_profile PRIVATE rmpwbc::locomotion_config rmpwbc::pat_locomotion rmpwbc::sim)
target_compile_definitions(tick_instruction_profile PRIVATE RMPWBC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_program(RMPWBC_VALGRIND valgrind)
if(RMPWBC_VALGRIND AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT RMPWBC_SANITIZE AND NOT RMPWBC_MARCH)
  add_test(NAME TickInstructionBudget
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_tick_instructions.sh $<TARGET_FILE:tick_instruction_profile>
                   ${CMAKE_CURRENT_BINARY_DIR}/tick_instructions 8800000 350000 2.0)
  set_tests_properties(TickInstructionBudget PROPERTIES LABELS "control;timing" TIMEOUT 600)
  # The same budgets while walking and turning (issue 26): forward, sideways and yaw rate at once from the first
  # step, 3.5 s (about 2 s of walking after the weight shift).
  add_test(NAME TickInstructionBudgetWalking
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_tick_instructions.sh $<TARGET_FILE:tick_instruction_profile>
                   ${CMAKE_CURRENT_BINARY_DIR}/tick_instructions_walking 8800000 350000 3.5 0.15 0.08 0.4)
  set_tests_properties(TickInstructionBudgetWalking PROPERTIES LABELS "control;timing" TIMEOUT 600)
else()
  message(STATUS "TickInstructionBudget not registered (needs valgrind and a portable Release build)")
endif()
# The sweep at scale: trials branched from a saved lead-in equal trials run from the start (row for row), a killed
# sweep resumes to the same result, shards merge into the one-machine result.
rmpwbc_add_test(test_push_sweep_branching SOURCES test_push_sweep_branching.cpp LIBS rmpwbc::push_recovery
                LABELS control)
# The cluster path: a 3-shard Slurm job array plus merge on a single-node Slurm started on localhost by the script
# (munged, slurmctld, slurmd by hand); the merged sweep.csv must equal the one-machine one. Skipped (exit 77, with
# the reason) only when the Slurm packages cannot be installed.
add_test(NAME SlurmPushSweep COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm/test-local-slurm.sh $<TARGET_FILE:pat-sim>)
set_tests_properties(SlurmPushSweep PROPERTIES LABELS "control;slurm" SKIP_RETURN_CODE 77 TIMEOUT 600)
# The MPC solved outside the controller (pat-firmware's MPC thread) equals the inline closed loop bit for bit.
rmpwbc_add_test(test_mpc_handoff SOURCES test_mpc_handoff.cpp
                LIBS rmpwbc::locomotion_config rmpwbc::pat_locomotion rmpwbc::sim LABELS control)
# pat-sim's command line (issue 18): every misread, ignored or hanging input of the issue is a clear exit-2 error.
rmpwbc_add_test(test_pat_sim_command_line SOURCES test_pat_sim_command_line.cpp LABELS control)
target_compile_definitions(test_pat_sim_command_line PRIVATE RMPWBC_PAT_SIM="$<TARGET_FILE:pat-sim>")
add_dependencies(test_pat_sim_command_line pat-sim)
# Fault injection in the closed loop (issue 18): each fault class of the fault table (docs/faults-and-bad-input.md) gets its defined reaction.
rmpwbc_add_test(test_fault_injection SOURCES test_fault_injection.cpp LIBS rmpwbc::fault_injection LABELS control)
# Development probe (not a test): the shank collision RMP's terms in a push's crossing step; see crossing_probe.cpp.
add_executable(crossing_probe crossing_probe.cpp)
target_link_libraries(crossing_probe PRIVATE rmpwbc::locomotion_config rmpwbc::push_recovery rmpwbc::sim)
# Development probe (not a test): which crossed stances the legs' capsules allow; see crossing_geometry_probe.cpp.
add_executable(crossing_geometry_probe crossing_geometry_probe.cpp)
target_link_libraries(crossing_geometry_probe PRIVATE rmpwbc::pat_scenarios)
# The walking command's shaper: clamp, deadband, timeout, rate limit, rejected input, bit-identical repeated runs.
rmpwbc_add_test(test_velocity_command SOURCES test_velocity_command.cpp LIBS rmpwbc::velocity_command LABELS control)
