sg_tool(sg-smooth SOURCES main.cpp model_run.cpp DEPS sg::smooth sg::io)
# sg-smooth needs no C++ shared library but Boost's option parser: with it and the C++ runtime
# linked in, the process starts ~0.6 ms sooner (two shared objects fewer to map and relocate;
# bench/gmsh/README.md). Not under the sanitizers (their runtime replaces parts of it), and not for
# the tools that load OpenCASCADE (a second C++ runtime beside the one its libraries bring).
find_library(SG_BOOST_PO_STATIC NAMES libboost_program_options.a)
if(NOT SG_SANITIZE AND SG_BOOST_PO_STATIC)
  target_link_libraries(sg-smooth PRIVATE ${SG_BOOST_PO_STATIC})
  target_link_options(sg-smooth PRIVATE -static-libstdc++ -static-libgcc -Wl,--as-needed)
endif()
