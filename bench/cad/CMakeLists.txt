# bench_cad: sg-import's library path (read, transfer, conversion, patch file written) against a
# bare OpenCASCADE read + transfer, side by side, on the five largest multi-face files.
add_executable(bench_cad bench_import.cpp)
target_compile_options(bench_cad PRIVATE ${SG_WARNINGS})
target_link_libraries(bench_cad PRIVATE sg::cad sg::io sg::core)
target_compile_definitions(bench_cad PRIVATE SG_SHARED_DIR="${SG_SHARED_DIR}")
set_target_properties(bench_cad PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
