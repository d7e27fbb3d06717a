sg_tool(sg-export SOURCES main.cpp DEPS sg::io)
# --quality needs libs/quality (cell_metric_fields.h); STEP/IGES export needs libs/cad's
# export_step_iges. Both are optional so that sg-export builds before and without them.
if(TARGET sg_quality)
  target_link_libraries(sg-export PRIVATE sg::quality)
  target_compile_definitions(sg-export PRIVATE SG_HAVE_QUALITY=1)
endif()
if(TARGET sg_cad AND EXISTS ${CMAKE_SOURCE_DIR}/libs/cad/src/export_step_iges.cpp)
  target_link_libraries(sg-export PRIVATE sg::cad)
  target_compile_definitions(sg-export PRIVATE SG_HAVE_CAD_EXPORT=1)
endif()
