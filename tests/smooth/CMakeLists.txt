sg_test(smooth_test
  SOURCES smooth_test_support.cpp surface_metric_test.cpp elliptic_smooth_test.cpp
          control_functions_test.cpp boundary_conditions_test.cpp
  DEPS sg::smooth sg::sample sg::nurbs sg::io
  LABELS smooth TIMEOUT 300)
