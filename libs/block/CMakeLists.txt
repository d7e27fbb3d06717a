# Model blocking (sg-block): faces -> logical blocks, one node distribution per CAD edge, interval
# assignment by GLPK's MILP solver, and the grids of blocks (sg-tfi --blocks).
find_path(SG_GLPK_INCLUDE_DIR glpk.h)
find_library(SG_GLPK_LIBRARY NAMES glpk)
if(NOT SG_GLPK_INCLUDE_DIR OR NOT SG_GLPK_LIBRARY)
  message(FATAL_ERROR "libs/block needs GLPK (glpk.h and libglpk): install the Debian package "
                      "libglpk-dev (scripts/setup does)")
endif()
file(GLOB SG_BLOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
sg_library(block
  SOURCES ${SG_BLOCK_SOURCES}
  DEPS sg::grid sg::io sg::nurbs sg::core
  PRIVATE_DEPS ${SG_GLPK_LIBRARY})
target_include_directories(sg_block SYSTEM PRIVATE ${SG_GLPK_INCLUDE_DIR})
