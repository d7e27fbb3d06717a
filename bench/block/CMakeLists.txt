# bench_block_shapes: writes the analytic solids the hole-blocking comparison uses (a plate with a
# round hole) as STEP, with OpenCASCADE; run.sh and holes.sh drive the tools.
add_executable(bench_block_shapes block_shapes.cpp)
target_include_directories(bench_block_shapes SYSTEM PRIVATE ${SG_OCCT_INCLUDE_DIR})
target_link_libraries(bench_block_shapes PRIVATE ${SG_OCCT_LIBS})
set_target_properties(bench_block_shapes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
