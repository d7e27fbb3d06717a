sg_library(nurbs
  SOURCES src/bspline.cpp src/basis.cpp src/evaluate.cpp src/project.cpp src/evaluate_batch.cpp
  DEPS sg::core)
