sg_test(smooth_test
  SOURCES smooth_test_support.cpp surface_metric_test.cpp elliptic_smooth_test.cpp
          control_functions_test.cpp boundary_conditions_test.cpp degenerate_sides_test.cpp
          grid_folding_test.cpp
  DEPS sg::smooth sg::grid sg::sample sg::nurbs sg::io
  LABELS smooth TIMEOUT 300)
# End to end through the tool (needs sg-smooth built; the real-face case also sg-import, sg-tfi).
sg_test(sg_smooth_cli_test
  SOURCES smooth_test_support.cpp sg_smooth_cli_test.cpp
  DEPS sg::smooth sg::sample sg::nurbs sg::io
  LABELS smooth cli TIMEOUT 300 NEEDS_SHARED)
if(TARGET sg-smooth)
  add_dependencies(sg_smooth_cli_test sg-smooth)
endif()
# Accuracy across C1 knot lines and of the boundary controls (a few seconds; also under ASan).
sg_test(smooth_accuracy_test
  SOURCES smooth_test_support.cpp knot_line_order_test.cpp dirichlet_orthogonal_spacing_test.cpp
  DEPS sg::smooth sg::grid sg::sample sg::nurbs sg::io
  LABELS smooth TIMEOUT 120)
# The solver: rounding floor, line relaxation beside a pole, sliding sides by multigrid, threads.
sg_test(smooth_solver_test
  SOURCES smooth_test_support.cpp multigrid_convergence_test.cpp sliding_sides_test.cpp
          cut_strips_test.cpp
  DEPS sg::smooth sg::grid sg::sample sg::nurbs sg::io
  LABELS smooth TIMEOUT 120)
# sliding_sides_test.cpp runs sg-import and sg-tfi for its real face.
foreach(tool sg-import sg-tfi)
  if(TARGET ${tool})
    add_dependencies(smooth_solver_test ${tool})
  endif()
endforeach()
# Issue 16 on real CAD (../shared/cad) and the samples through the tools: the worst faces of the
# old default, poles, clustered sides, the badly parametrized sample, refusals. Skipped (77)
# without the data or the tools.
sg_test(real_cad_smooth_test
  SOURCES smooth_test_support.cpp real_cad_smooth_test.cpp
  DEPS sg::smooth sg::grid sg::sample sg::quality sg::nurbs sg::io
  LABELS smooth cli data TIMEOUT 600 ARGS "~[surface_form]")
set_tests_properties(real_cad_smooth_test PROPERTIES SKIP_RETURN_CODE 77)
# The surface form's cases (turbine 38 and 40, ~200 s under the sanitizers, every retry before it
# failing first) as a test of their own, so that ctest -j runs them beside the rest.
add_test(NAME real_cad_smooth_surface_form_test COMMAND real_cad_smooth_test "[surface_form]")
set_tests_properties(real_cad_smooth_surface_form_test PROPERTIES TIMEOUT 600
                     LABELS "smooth;cli;data" SKIP_RETURN_CODE 77)
foreach(tool sg-import sg-tfi sg-smooth sg-sample sg-fit)
  if(TARGET ${tool})
    add_dependencies(real_cad_smooth_test ${tool})
  endif()
endforeach()
# sg-smooth --blocks --bc shared=floating on the sewn sample rocket and on five blocks of
# exhaust.stp (../shared/cad; ~12 s, ~150 s under ASan): sg-sample, sg-import, sg-block, sg-tfi --blocks, sg-smooth,
# sg-quality; skipped (77) without those tools or the data.
sg_test(model_smooth_test
  SOURCES model_smooth_test.cpp
  DEPS sg::block sg::io sg::nurbs nlohmann_json::nlohmann_json
  LABELS smooth cli model data TIMEOUT 600)
set_tests_properties(model_smooth_test PROPERTIES SKIP_RETURN_CODE 77)
foreach(tool sg-sample sg-import sg-block sg-tfi sg-smooth sg-quality)
  if(TARGET ${tool})
    add_dependencies(model_smooth_test ${tool})
  endif()
endforeach()
