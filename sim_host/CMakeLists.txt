# The host simulation: ODE world, sensor emulators, detectors, the lockstep simulation and the pat-sim tool.
rmpwbc_add_module_folders()
