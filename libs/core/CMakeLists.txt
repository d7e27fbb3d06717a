sg_library(core
  SOURCES src/error.cpp src/atomic_file.cpp src/tool_main.cpp src/progress.cpp src/sha256.cpp
          src/xml_escaped.cpp src/read_bytes.cpp src/units.cpp
  DEPS Boost::program_options Threads::Threads)
target_compile_definitions(sg_core PRIVATE SG_VERSION="${PROJECT_VERSION}")
