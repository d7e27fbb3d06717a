# The algebraic grid of paper §4: boundary distributions, distribution grid (s,t), TFI in (u,v),
# face regions, and the side curves the smoother slides boundary nodes along.
file(GLOB SG_GRID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
sg_library(grid
  SOURCES ${SG_GRID_SOURCES}
  DEPS sg::io sg::nurbs sg::quality sg::core)
