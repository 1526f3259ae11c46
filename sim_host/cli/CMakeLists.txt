# The programs: pat-sim (Pat's scenarios and experiments), mc-sim (Mini Cheetah's), pat-motor-emulator (Pat's
# motors on a SocketCAN interface). Each is a thin command line over the libraries of scenarios/ and experiments/.
# They land in <build>/sim_host/ whatever folder their sources are in.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/sim_host)
rmpwbc_add_module_folders()
