# The elliptic surface grid generator of Khamayseh & Mastin 1996 §3-§4: kernels, control functions,
# boundary conditions, the SOR baseline and the FAS multigrid solver.
file(GLOB SG_SMOOTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
sg_library(smooth
  SOURCES ${SG_SMOOTH_SOURCES}
  DEPS sg::block sg::grid sg::io sg::nurbs sg::quality sg::core
  PRIVATE_DEPS Threads::Threads)
