rmpwbc_add_test(test_rmp SOURCES test_rmp_algebra.cpp test_collision_rmp.cpp test_distance_task_map.cpp
                LIBS rmpwbc::rmp LABELS rmp)
