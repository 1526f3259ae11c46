# Run-time detectors the experiments count: self-collision between leg capsules, falls.
add_library(rmpwbc_sim_detectors STATIC self_collision_detector.cpp)
add_library(rmpwbc::sim_detectors ALIAS rmpwbc_sim_detectors)
target_link_libraries(rmpwbc_sim_detectors PUBLIC rmpwbc_options rmpwbc::model_description)
