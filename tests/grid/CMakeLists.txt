# libs/grid and sg-tfi tests. grid_test is pure (in-memory NURBS with exact answers); sg_tfi_test
# runs the built tools on ../shared/cad (sg-import first; skipped with a WARN if it is not built).
sg_test(grid_test
  SOURCES side_path_test.cpp side_curve_test.cpp boundary_distribution_test.cpp tfi_test.cpp
          tfi_grid_test.cpp face_region_test.cpp
  DEPS sg::grid LABELS grid TIMEOUT 120)
target_include_directories(grid_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
