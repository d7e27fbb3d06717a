cmake_minimum_required(VERSION 3.20)
project(surfgrid VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Our own code builds without warnings; third-party headers come in as SYSTEM.
set(SG_WARNINGS -Wall -Wextra -Wno-unknown-pragmas)

option(SG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# include(CTest) must come before find_package(CGAL): CGAL switches BUILD_TESTING off.
include(CTest)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
# OpenCASCADE: no COMPONENTS (the Debian config names absent Draw libraries); we link TK* by name.
find_package(OpenCASCADE CONFIG REQUIRED)
# The package's config names its headers; the Debian path is the fallback for configs that do not.
if(OpenCASCADE_INCLUDE_DIR AND EXISTS "${OpenCASCADE_INCLUDE_DIR}/Standard.hxx")
  set(SG_OCCT_INCLUDE_DIR "${OpenCASCADE_INCLUDE_DIR}")
else()
  set(SG_OCCT_INCLUDE_DIR /usr/include/opencascade)
endif()
find_package(CGAL REQUIRED)

set(SG_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared data folder (cad/, points/, paper/)")
get_filename_component(SG_SHARED_DIR "${SG_SHARED_DIR}" ABSOLUTE)

include(${CMAKE_SOURCE_DIR}/cmake/SgLibrary.cmake)

# sg_tool(NAME SOURCES... DEPS ...): a command-line tool, tools/NAME/main.cpp.
function(sg_tool name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE ${SG_WARNINGS})
  target_link_libraries(${name} PRIVATE sg::core ${A_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

set(SG_OCCT_LIBS TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKShHealing
    TKPrim TKBool TKBO TKXSBase TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES)

foreach(lib core nurbs io sample cad grid block fit smooth quality)
  if(EXISTS ${CMAKE_SOURCE_DIR}/libs/${lib}/CMakeLists.txt)
    add_subdirectory(libs/${lib})
  endif()
endforeach()

file(GLOB SG_TOOL_DIRS LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/tools/sg-*)
foreach(dir ${SG_TOOL_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
