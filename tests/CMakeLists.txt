# Catch2 v2 (Debian's catch2 package is header-only): one shared main, compiled once.
find_path(CATCH2_INCLUDE_DIR catch2/catch.hpp REQUIRED)
add_library(sg_catch_main STATIC catch_main.cpp support/test_support.cpp)
target_include_directories(sg_catch_main PUBLIC ${CATCH2_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(sg_catch_main PRIVATE SG_SHARED_DIR="${SG_SHARED_DIR}" SG_TOOL_DIR="${CMAKE_BINARY_DIR}/bin")

# sg_test(NAME SOURCES... DEPS ... [LABELS ...] [ARGS ...]): a Catch2 test executable registered
# with ctest, run with ARGS (a Catch2 test spec, to split one binary into several ctest tests).
# Tests find ../shared through SG_SHARED_DIR and the built tools through SG_TOOL_DIR.
# NEEDS_SHARED: some of its cases read ../shared without test::have_shared(); without the shared
# directory the whole binary is skipped (catch_main.cpp), not failed.
function(sg_test name)
  cmake_parse_arguments(A "NEEDS_SHARED" "TIMEOUT" "SOURCES;DEPS;LABELS;ARGS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${SG_WARNINGS})
  target_link_libraries(${name} PRIVATE sg_catch_main ${A_DEPS})
  target_compile_definitions(${name} PRIVATE SG_SHARED_DIR="${SG_SHARED_DIR}"
                             SG_TOOL_DIR="${CMAKE_BINARY_DIR}/bin"
                             SG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} ${A_ARGS})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  # 77: test::skip() was called (data or a tool missing) and nothing failed (catch_main.cpp).
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}"
                                          SKIP_RETURN_CODE 77)
  if(A_NEEDS_SHARED)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "SG_TEST_NEEDS_SHARED=1")
  endif()
endfunction()

foreach(dir core nurbs io sample cad grid block fit smooth quality export cli samples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
