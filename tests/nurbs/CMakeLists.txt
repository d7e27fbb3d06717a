# libs/nurbs tests. nurbs_test is pure (no OpenCASCADE); nurbs_occt_test cross-checks against
# OpenCASCADE, which only the tests link (libs/nurbs never does).
sg_test(nurbs_test SOURCES bspline_test.cpp project_test.cpp evaluate_batch_test.cpp
        insert_knot_test.cpp arc_length_test.cpp evaluate_test.cpp project_crease_test.cpp
        DEPS sg::nurbs LABELS nurbs
        TIMEOUT 120)
target_include_directories(nurbs_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

sg_test(nurbs_occt_test SOURCES evaluate_occt_test.cpp insert_knot_occt_test.cpp
        curve_occt_test.cpp DEPS sg::nurbs ${SG_OCCT_LIBS}
        LABELS nurbs TIMEOUT 120)
target_include_directories(nurbs_occt_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(nurbs_occt_test SYSTEM PRIVATE ${SG_OCCT_INCLUDE_DIR})

# project_point on real faces with creases (through sg-import; warns and skips without it).
sg_test(nurbs_cad_project_test SOURCES project_cad_test.cpp DEPS sg::nurbs sg::io LABELS nurbs
        TIMEOUT 120)
