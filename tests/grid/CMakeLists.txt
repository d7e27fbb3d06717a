# libs/grid and sg-tfi tests. grid_test is pure (in-memory NURBS with exact answers); sg_tfi_test
# runs the built tools on ../shared/cad (sg-import first; skipped with a WARN if it is not built).
sg_test(grid_test
  SOURCES side_path_test.cpp side_curve_test.cpp boundary_distribution_test.cpp tfi_test.cpp
          tfi_grid_test.cpp face_region_test.cpp
  DEPS sg::grid LABELS grid TIMEOUT 120)
target_include_directories(grid_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(TARGET sg-tfi)
  # OpenCASCADE only for the independent closest-point check (occt_distance.cpp).
  sg_test(sg_tfi_test SOURCES sg_tfi_test.cpp occt_distance.cpp DEPS sg::grid sg::io sg::nurbs
          ${SG_OCCT_LIBS}
          LABELS grid cli TIMEOUT 180)
  target_include_directories(sg_tfi_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(sg_tfi_test SYSTEM PRIVATE ${SG_OCCT_INCLUDE_DIR})
  add_dependencies(sg_tfi_test sg-tfi)
  if(TARGET sg-import)
    add_dependencies(sg_tfi_test sg-import)
  endif()
endif()
