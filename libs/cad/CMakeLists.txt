# libs/cad: the only code that includes OpenCASCADE (DESIGN.md). IGES/STEP -> patches, patches ->
# IGES/STEP. OCCT types stay in src/; the public headers use surfgrid types only.
file(GLOB SG_CAD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
find_library(SG_TBB_LIBRARY NAMES tbb)
set(SG_CAD_TBB "")
if(SG_TBB_LIBRARY)
  set(SG_CAD_TBB ${SG_TBB_LIBRARY})
endif()
sg_library(cad
  SOURCES ${SG_CAD_SOURCES}
  DEPS sg::io sg::nurbs sg::core
  PRIVATE_DEPS ${SG_OCCT_LIBS} ${SG_CAD_TBB} Threads::Threads)
target_include_directories(sg_cad SYSTEM PRIVATE ${SG_OCCT_INCLUDE_DIR})
# OCCT 7.6 headers derive from std::iterator (deprecated in C++17).
target_compile_options(sg_cad PRIVATE -Wno-deprecated-declarations)
