sg_library(nurbs
  SOURCES src/bspline.cpp src/basis.cpp src/evaluate.cpp src/project.cpp
  DEPS sg::core)
