# Benchmarks: small harnesses printing tables of figures and ratios (not run by ctest).
# Each subfolder bench/NAME has its own CMakeLists.txt; targets are named bench_NAME...
find_package(benchmark QUIET)
file(GLOB SG_BENCH_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${SG_BENCH_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
