# Surface D2 throughput: our batched grid evaluator vs point-by-point evaluation and OpenCASCADE.
add_executable(bench_nurbs_surface_d2 surface_d2_bench.cpp)
target_compile_options(bench_nurbs_surface_d2 PRIVATE ${SG_WARNINGS})
target_link_libraries(bench_nurbs_surface_d2 PRIVATE sg::nurbs ${SG_OCCT_LIBS})
# The random test shapes and the OCCT conversion are shared with tests/nurbs.
target_include_directories(bench_nurbs_surface_d2 PRIVATE ${CMAKE_SOURCE_DIR}/tests/nurbs)
target_include_directories(bench_nurbs_surface_d2 SYSTEM PRIVATE ${SG_OCCT_INCLUDE_DIR})
