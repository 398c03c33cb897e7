cmake_minimum_required(VERSION 3.25)
project(Macchia VERSION 0.1.0 LANGUAGES C CXX)

# Release unless asked otherwise: the pipeline crunches millions of cells.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MACCHIA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MACCHIA_BUILD_TESTS "Build the test suite" ON)
option(MACCHIA_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MacchiaCompilerSettings)
include(MacchiaDependencies)

# The layers, lowest first (docs/development.md): each may use only those
# before it; cmake/CheckLayers.cmake enforces it on includes and links.
add_subdirectory(geo)
add_subdirectory(classify)
add_subdirectory(src)
add_subdirectory(bundle)
add_subdirectory(render)
add_subdirectory(src/app)

if(MACCHIA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MACCHIA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
