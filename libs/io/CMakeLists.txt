# Every src/*.cpp belongs to the library: patch and grid files, and the exports (Plot3D, VTK, CGNS).
file(GLOB SG_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
find_library(SG_CGNS_LIBRARY NAMES cgns REQUIRED)
find_path(SG_CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
sg_library(io
  SOURCES ${SG_IO_SOURCES}
  DEPS sg::nurbs
  PRIVATE_DEPS nlohmann_json::nlohmann_json ${SG_CGNS_LIBRARY})
target_include_directories(sg_io SYSTEM PRIVATE ${SG_CGNS_INCLUDE_DIR})
