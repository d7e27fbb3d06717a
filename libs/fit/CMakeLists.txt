# Least-squares fitting of B-spline patches to points (sg-fit). All CGAL use is in
# src/mesh_parameters.cpp (point-set I/O and mesh parameterization): CGAL headers compile slowly,
# so nothing else includes them and CGAL is a private dependency.
sg_library(fit
  SOURCES src/read_points.cpp src/plane_parameters.cpp src/surface_parameters.cpp
          src/structured_parameters.cpp src/mesh_parameters.cpp src/fit_knots.cpp
          src/thin_plate_energy.cpp src/band_cholesky.cpp src/least_squares_fit.cpp src/choose_fairing.cpp
          src/point_distances.cpp src/robust_weights.cpp src/fit_surface.cpp src/fit_report.cpp
  DEPS sg::nurbs sg::io Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json)
