sg_test(io_test
  SOURCES patch_file_test.cpp grid_file_test.cpp formats_test.cpp corrupt_files_test.cpp
          file_kind_test.cpp io_fixtures.cpp
  DEPS sg::io nlohmann_json::nlohmann_json
  LABELS io TIMEOUT 120)
if(TARGET sg-info)
  sg_test(sg_info_test SOURCES sg_info_test.cpp io_fixtures.cpp
    DEPS sg::io nlohmann_json::nlohmann_json LABELS io cli TIMEOUT 120)
  add_dependencies(sg_info_test sg-info)
  foreach(tool sg-import sg-tfi)
    if(TARGET ${tool})
      add_dependencies(sg_info_test ${tool})
    endif()
  endforeach()
endif()
