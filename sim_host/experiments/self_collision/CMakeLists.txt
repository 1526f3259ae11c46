# The paper's high-speed self-collision experiment on Mini Cheetah (welded upside down; none / APF / CBF / RMP):
# the controller with its 24 capsule pairs (mc_collision_controller, mc_whole_body_controller: each compiled once),
# the scenario, the sweep over gains and its outputs (Fig. 5 and 6).
add_library(rmpwbc_self_collision STATIC mc_collision_scenario.cpp mc_collision_sweep.cpp mc_collision_outputs.cpp
            mc_collision_controller.cpp mc_whole_body_controller.cpp)
add_library(rmpwbc::self_collision ALIAS rmpwbc_self_collision)
target_link_libraries(rmpwbc_self_collision PUBLIC rmpwbc::sim_world rmpwbc::sim_detectors rmpwbc::sim_sensors
                      rmpwbc::sim_plot rmpwbc::collision rmpwbc::model_mini_cheetah rmpwbc::progress_line
                      Threads::Threads)
