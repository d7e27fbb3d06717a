# bench_smooth: scaling of the elliptic smoother (SOR baseline and FAS multigrid) on a curved
# surface, 65^2 .. 1025^2 nodes to relative residual 1e-10. Not run by ctest.
add_executable(bench_smooth smooth_scaling.cpp ${CMAKE_SOURCE_DIR}/tests/smooth/smooth_test_support.cpp)
target_include_directories(bench_smooth PRIVATE ${CMAKE_SOURCE_DIR}/tests/smooth)
target_compile_options(bench_smooth PRIVATE ${SG_WARNINGS})
target_link_libraries(bench_smooth PRIVATE sg::smooth sg::grid sg::cad sg::sample sg::nurbs sg::io)
# --case blade reads a real face from ../shared/cad.
target_compile_definitions(bench_smooth PRIVATE SG_SHARED_DIR="${SG_SHARED_DIR}")
