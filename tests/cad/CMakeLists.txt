# libs/cad tests. The import tests read ../shared/cad; the large files are tagged [slow] and
# registered as their own ctest entries so that `ctest -j2` runs them beside the rest.
sg_test(cad_test SOURCES import_step_iges_test.cpp detect_cad_format_test.cpp export_step_iges_test.cpp
        sg_import_cli_test.cpp write_sample_step_test.cpp         cad_test_support.cpp
        DEPS sg::cad sg::io sg::nurbs LABELS cad TIMEOUT 300 NEEDS_SHARED)
# Split by tag (one process each) for parallel runs: fast part and the [slow] large files.
add_test(NAME cad_test_slow COMMAND cad_test "[slow]")
set_tests_properties(cad_test_slow PROPERTIES TIMEOUT 300 LABELS "cad;slow" SKIP_RETURN_CODE 77
                                              ENVIRONMENT "SG_TEST_NEEDS_SHARED=1")
add_dependencies(cad_test sg-import)
