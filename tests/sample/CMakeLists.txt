sg_test(sample_test SOURCES construct_test.cpp sample_geometry_test.cpp DEPS sg::sample LABELS sample)
