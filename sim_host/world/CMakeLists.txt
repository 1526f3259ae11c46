# The ODE world of a robot built from its model::RobotDescription (bodies, hinges, capsules, feet, ground).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

add_library(rmpwbc_sim_world STATIC ode_runtime.cpp ode_world.cpp)
add_library(rmpwbc::sim_world ALIAS rmpwbc_sim_world)
target_link_libraries(rmpwbc_sim_world PUBLIC rmpwbc_options rmpwbc::model_description PRIVATE PkgConfig::ODE)
# ODE's headers are third-party: SYSTEM so the project's warnings-as-errors do not apply to them. Only the .cpp
# files include them; the public headers of this library are ODE-free.
get_target_property(_ode_includes PkgConfig::ODE INTERFACE_INCLUDE_DIRECTORIES)
if(_ode_includes)
  target_include_directories(rmpwbc_sim_world SYSTEM PRIVATE ${_ode_includes})
endif()
