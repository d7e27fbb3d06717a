# libFuzzer harnesses for the file readers and the gate expressions. A separate CMake project
# (the normal gcc build never sees it), built with clang and -fsanitize=fuzzer,address,undefined:
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14
# scripts/fuzz-smoke does that and runs each harness briefly on its corpus/<harness>/ seeds.
cmake_minimum_required(VERSION 3.20)
project(surfgrid_fuzz LANGUAGES CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
get_filename_component(SG_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

set(SG_WARNINGS -Wall -Wextra -Wno-unknown-pragmas)
# Every library is instrumented for coverage and sanitizers; only the harnesses link libFuzzer.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

include(${SG_ROOT}/cmake/SgLibrary.cmake)
set(PROJECT_VERSION 0.0.0-fuzz)
foreach(lib core nurbs io quality)
  add_subdirectory(${SG_ROOT}/libs/${lib} ${CMAKE_BINARY_DIR}/libs/${lib})
endforeach()
# Only the point reader of libs/fit (the rest needs CGAL and is not a reader).
add_library(sg_fuzz_read_points STATIC ${SG_ROOT}/libs/fit/src/read_points.cpp)
target_include_directories(sg_fuzz_read_points PUBLIC ${SG_ROOT}/libs/fit/include)
target_link_libraries(sg_fuzz_read_points PUBLIC sg::io Eigen3::Eigen)

function(sg_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${SG_WARNINGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()
sg_fuzzer(fuzz_patch_file sg::io)
sg_fuzzer(fuzz_grid_file sg::io sg::quality)
sg_fuzzer(fuzz_points sg_fuzz_read_points)
sg_fuzzer(fuzz_plot3d sg::io)
sg_fuzzer(fuzz_gate sg::quality)
sg_fuzzer(fuzz_blocks_file sg::io)
