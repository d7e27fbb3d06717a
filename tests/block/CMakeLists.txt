# libs/block and sg-block. block_test is pure (interval assignment with known optima, the blocks
# file round trip and its refusals); block_model_test runs sg-import, sg-block and sg-tfi --blocks
# on ../shared/cad models and on a capped cylinder made here with OpenCASCADE, and checks the grid
# files' coordinates. It is SKIPPED (exit 77) when a tool or the shared data is missing.
sg_test(block_test SOURCES interval_assignment_test.cpp blocks_file_test.cpp vertex_grading_test.cpp
        DEPS sg::block sg::io LABELS block TIMEOUT 60)
target_include_directories(block_test PRIVATE ${CMAKE_SOURCE_DIR}/libs/block/src) # vertex_grading.h
if(TARGET sg-block AND TARGET sg-tfi AND TARGET sg-import)
  # TKFillet only for the filleted box the test makes.
  sg_test(block_model_test SOURCES block_model_test.cpp DEPS sg::block sg::grid sg::io ${SG_OCCT_LIBS} TKFillet
          LABELS block cli TIMEOUT 180)
  target_include_directories(block_model_test SYSTEM PRIVATE ${SG_OCCT_INCLUDE_DIR})
  set_tests_properties(block_model_test PROPERTIES SKIP_RETURN_CODE 77)
  add_dependencies(block_model_test sg-block sg-tfi sg-import)
endif()
