sg_library(nurbs
  SOURCES src/bspline.cpp src/basis.cpp src/evaluate.cpp src/project.cpp src/evaluate_batch.cpp src/insert_knot.cpp src/arc_length.cpp
          src/gauss_legendre.cpp
  DEPS sg::core)
