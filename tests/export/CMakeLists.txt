# Exporters (libs/io export_*, plot3d) and sg-export, checked by our reader and by readers no one
# here wrote (VTK, cgnscheck): see the Python scripts beside this file.
find_library(SG_TEST_CGNS_LIBRARY NAMES cgns REQUIRED)
sg_test(export_test SOURCES plot3d_test.cpp export_cgns_test.cpp block_orientation_test.cpp
        DEPS sg::io ${SG_TEST_CGNS_LIBRARY} LABELS export TIMEOUT 60)
sg_test(export_readers_test SOURCES readers_test.cpp DEPS sg::io nlohmann_json::nlohmann_json
        LABELS export TIMEOUT 120)
if(TARGET sg-export)
  sg_test(export_cli_test SOURCES sg_export_test.cpp
          DEPS sg::io nlohmann_json::nlohmann_json ${SG_TEST_CGNS_LIBRARY} LABELS export cli
          TIMEOUT 120)
  add_dependencies(export_cli_test sg-export)
  foreach(tool sg-sample sg-import sg-block sg-tfi sg-smooth)
    if(TARGET ${tool})
      add_dependencies(export_cli_test ${tool})
    endif()
  endforeach()
  if(TARGET sg_quality)
    target_link_libraries(export_cli_test PRIVATE sg::quality)
    target_compile_definitions(export_cli_test PRIVATE SG_HAVE_QUALITY=1)
  endif()
endif()
