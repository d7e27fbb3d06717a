add_executable(bench_fit bench_fit.cpp)
target_compile_options(bench_fit PRIVATE ${SG_WARNINGS})
target_include_directories(bench_fit PRIVATE ${CMAKE_SOURCE_DIR}/tests/fit)
target_link_libraries(bench_fit PRIVATE sg::fit)
