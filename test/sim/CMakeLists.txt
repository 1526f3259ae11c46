# Simulator tests: the ODE world, sensor emulators, detectors, the lockstep simulation.
rmpwbc_add_test(test_sim_world SOURCES test_sim_world.cpp LIBS rmpwbc::sim_world LABELS sim)
rmpwbc_add_test(test_sim_sensors SOURCES test_sim_sensors.cpp LIBS rmpwbc::sim_sensors LABELS sim)
rmpwbc_add_test(test_sim_detectors SOURCES test_sim_detectors.cpp LIBS rmpwbc::sim_detectors LABELS sim)
rmpwbc_add_test(test_sim_dynamics SOURCES test_sim_dynamics.cpp LIBS rmpwbc::sim_world rmpwbc::model_pat LABELS sim)
rmpwbc_add_test(test_mit_bus_actuation SOURCES test_mit_bus_actuation.cpp LIBS rmpwbc::sim LABELS sim)
rmpwbc_add_test(test_sim_stand SOURCES test_sim_stand.cpp LIBS rmpwbc::pat_scenarios rmpwbc::sim_plot LABELS sim)
rmpwbc_add_benchmark(bench_sim_stand SOURCES bench_sim_stand.cpp LIBS rmpwbc::pat_scenarios)
