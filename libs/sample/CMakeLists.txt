sg_library(sample
  SOURCES src/construct.cpp src/sample_geometry.cpp
  DEPS sg::io sg::nurbs)
