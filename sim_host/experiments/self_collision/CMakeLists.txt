# The paper's high-speed self-collision experiment on Mini Cheetah (welded upside down; none / APF / CBF / RMP):
# the controller with its 24 capsule pairs (mc_collision_controller, mc_whole_body_controller: each compiled once),
# every method's parameters (mc_collision_params), the scenario and its metrics, the thread pool, the original
# sweep over gains and its outputs (Fig. 5 and 6), and the tuned comparison on training / held-out seeds (search,
# selection, tuning, outputs).
add_library(rmpwbc_self_collision STATIC mc_collision_scenario.cpp mc_collision_sweep.cpp mc_collision_outputs.cpp
            mc_collision_controller.cpp mc_whole_body_controller.cpp mc_collision_params.cpp mc_collision_metrics.cpp
            mc_trial_pool.cpp mc_seed_split.cpp mc_collision_search.cpp mc_collision_selection.cpp
            mc_collision_tuning.cpp mc_collision_tune_outputs.cpp mc_collision_config_file.cpp)
add_library(rmpwbc::self_collision ALIAS rmpwbc_self_collision)
target_link_libraries(rmpwbc_self_collision PUBLIC rmpwbc::sim_world rmpwbc::sim_detectors rmpwbc::sim_sensors
                      rmpwbc::sim_plot rmpwbc::collision rmpwbc::model_mini_cheetah rmpwbc::progress_line
                      rmpwbc::config Threads::Threads)
# The scaling measurement (mc_collision_scaling): Mini Cheetah with split shanks (more distinct close pairs), its
# controller compiled once (mc_scaling_controller), the 5 s replay. A library of its own so that the experiment's
# tests do not compile the second controller.
add_library(rmpwbc_self_collision_scaling STATIC mc_scaling_controller.cpp mc_collision_scaling.cpp
            mc_collision_scaling_outputs.cpp)
add_library(rmpwbc::self_collision_scaling ALIAS rmpwbc_self_collision_scaling)
target_link_libraries(rmpwbc_self_collision_scaling PUBLIC rmpwbc::self_collision)
