# Grid quality: Verdict and CFD metrics per cell, statistics, reports (text, JSON, CSV, HTML) and
# gates. The entry point of sg-quality is quality_report.h.
file(GLOB SG_QUALITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
sg_library(quality
  SOURCES ${SG_QUALITY_SOURCES}
  DEPS sg::io sg::nurbs sg::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
