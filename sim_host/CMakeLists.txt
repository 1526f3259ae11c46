# The host simulation: ODE world, sensor emulators, detectors, the lockstep simulation and the pat-sim tool.
# Every subfolder with a CMakeLists.txt is one module of this part of the tree.
file(GLOB _modules LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _modules)
foreach(_module ${_modules})
  if(IS_DIRECTORY ${_module} AND EXISTS ${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
