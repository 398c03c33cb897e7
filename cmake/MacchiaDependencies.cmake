# Every dependency is a Debian 12 package (see scripts/install-deps); nothing is
# vendored or downloaded.
find_package(PkgConfig REQUIRED)

list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib 2 REQUIRED)
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
  target_include_directories(GeographicLib::GeographicLib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
  target_link_libraries(GeographicLib::GeographicLib INTERFACE ${GeographicLib_LIBRARIES})
endif()

find_package(GDAL CONFIG REQUIRED)
# SQLite: the GeoPackage R-tree is bulk-loaded into the file GDAL wrote.
find_package(SQLite3 REQUIRED)
# libpng directly for macchia-mesh's heightmaps (src/io/png_heightmap.cpp).
find_package(PNG REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs ml)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CGAL CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
find_package(glfw3 3.3 CONFIG REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(imgui REQUIRED IMPORTED_TARGET imgui)

if(MACCHIA_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(MACCHIA_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()

# libnova (sun position) ships no CMake or pkg-config file: an imported target.
find_path(NOVA_INCLUDE_DIR libnova/solar.h REQUIRED)
find_library(NOVA_LIBRARY nova REQUIRED)
add_library(libnova::nova UNKNOWN IMPORTED)
set_target_properties(libnova::nova PROPERTIES IMPORTED_LOCATION ${NOVA_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${NOVA_INCLUDE_DIR})
