sg_test(fit_test
  SOURCES read_points_test.cpp plane_parameters_test.cpp thin_plate_energy_test.cpp
          band_cholesky_test.cpp
          fit_surface_test.cpp structured_fit_test.cpp mesh_parameters_test.cpp
          autzen_fit_test.cpp
  DEPS sg::fit sg::io
  LABELS fit TIMEOUT 300 NEEDS_SHARED)
sg_test(fit_cli_test
  SOURCES sg_fit_cli_test.cpp
  DEPS sg::fit sg::io nlohmann_json::nlohmann_json
  LABELS fit cli TIMEOUT 300)
add_dependencies(fit_cli_test sg-fit)
