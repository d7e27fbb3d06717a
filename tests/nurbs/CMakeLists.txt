# libs/nurbs tests. nurbs_test is pure (no OpenCASCADE); nurbs_occt_test cross-checks against
# OpenCASCADE, which only the tests link (libs/nurbs never does).
sg_test(nurbs_test SOURCES project_test.cpp DEPS sg::nurbs LABELS nurbs TIMEOUT 120)
target_include_directories(nurbs_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
