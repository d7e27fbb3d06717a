sg_test(core_test SOURCES error_test.cpp atomic_file_test.cpp parallel_test.cpp sha256_test.cpp DEPS sg::core LABELS core)
