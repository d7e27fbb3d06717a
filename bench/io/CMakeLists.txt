# bench_io: write and read a 1000x1000-node grid file, binary and text (target < 1 s each, binary).
add_executable(bench_io bench_grid_file.cpp)
target_compile_options(bench_io PRIVATE ${SG_WARNINGS})
target_link_libraries(bench_io PRIVATE sg::io)
