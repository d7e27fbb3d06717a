# sg_library(NAME SOURCES... DEPS ... PRIVATE_DEPS ...): a library under libs/NAME with public
# headers in include/. Shared by the root project and the fuzz build (tests/fuzz), so that the
# libraries' own CMakeLists.txt work unchanged in both.
function(sg_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(sg_${name} STATIC ${A_SOURCES})
  add_library(sg::${name} ALIAS sg_${name})
  target_include_directories(sg_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(sg_${name} PRIVATE ${SG_WARNINGS})
  target_link_libraries(sg_${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
endfunction()
