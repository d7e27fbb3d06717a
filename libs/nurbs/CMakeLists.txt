sg_library(nurbs
  SOURCES src/bspline.cpp src/basis.cpp src/evaluate.cpp
  DEPS sg::core)
