sg_test(verdict_quad_test SOURCES verdict_quad_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(cell_metrics_test SOURCES cell_metrics_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(verdict_vtk_test SOURCES verdict_vtk_test.cpp DEPS sg::quality sg::io LABELS quality TIMEOUT 120)
sg_test(metric_statistics_test SOURCES metric_statistics_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(quality_gate_test SOURCES quality_gate_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(model_quality_test SOURCES model_quality_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(sg_quality_test SOURCES sg_quality_test.cpp
        DEPS sg::quality sg::io nlohmann_json::nlohmann_json LABELS quality cli TIMEOUT 240)
add_dependencies(sg_quality_test sg-quality)
# exhaust.stp through the tools; SKIPPED (exit 77) when ../shared or a tool is missing.
if(TARGET sg-block AND TARGET sg-tfi AND TARGET sg-import)
  sg_test(model_growth_test SOURCES model_growth_test.cpp
          DEPS sg::quality sg::io nlohmann_json::nlohmann_json LABELS quality cli TIMEOUT 120)
  add_dependencies(model_growth_test sg-quality sg-block sg-tfi sg-import)
endif()
