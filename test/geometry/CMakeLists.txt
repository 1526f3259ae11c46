rmpwbc_add_test(test_geometry SOURCES test_segment_closest_points.cpp test_capsule_distance.cpp
                LIBS rmpwbc::geometry LABELS geometry)
