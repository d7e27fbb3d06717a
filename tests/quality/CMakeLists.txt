sg_test(verdict_quad_test SOURCES verdict_quad_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(cell_metrics_test SOURCES cell_metrics_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
sg_test(verdict_vtk_test SOURCES verdict_vtk_test.cpp DEPS sg::quality LABELS quality TIMEOUT 60)
