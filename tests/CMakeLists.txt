# The test suite (GoogleTest via ctest). Tests mirror the modules; tests that
# need an OpenGL context carry the "gl" label so a machine without GL can skip
# them (ctest -LE gl); CI runs them all.
include(GoogleTest)

set(MACCHIA_TEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${MACCHIA_TEST_TMP})

add_library(macchia_test_support STATIC support/test_support.cpp support/gltf_check.cpp support/image_compare.cpp)
target_include_directories(macchia_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(macchia_test_support PUBLIC
  MACCHIA_SAMPLES="${PROJECT_SOURCE_DIR}/data_samples"
  MACCHIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MACCHIA_TEST_TMP="${MACCHIA_TEST_TMP}"
  MACCHIA_EXE="$<TARGET_FILE:macchia>")
target_link_libraries(macchia_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json macchia::core)
add_dependencies(macchia_test_support macchia)

# macchia_add_test(NAME SOURCES... [LIBS ...] [LABELS ...])
function(macchia_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE macchia_test_support GTest::gtest_main ${T_LIBS})
  macchia_target_settings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${T_LABELS}"
    ENVIRONMENT "GDAL_PAM_ENABLED=NO;MACCHIA_CACHE_DIR=${MACCHIA_TEST_TMP}/stage-cache")
endfunction()

macchia_add_test(geo_tests
  SOURCES geo/local_frame_test.cpp geo/raster_source_test.cpp geo/terrain_params_test.cpp
          geo/synthetic_terrain_test.cpp
  LIBS macchia::geo GDAL::GDAL GeographicLib::GeographicLib)

macchia_add_test(classify_tests
  SOURCES classify/classifier_test.cpp classify/haze_test.cpp classify/coast_test.cpp
  LIBS macchia::classify opencv_core opencv_imgproc)

macchia_add_test(weights_tests
  SOURCES weights/weights_test.cpp
  LIBS macchia::core)

macchia_add_test(scatter_tests
  SOURCES scatter/scatter_test.cpp
  LIBS macchia::core TBB::tbb)

find_package(TinyGLTF CONFIG REQUIRED)
macchia_add_test(mesh_tests
  SOURCES mesh/mesh_test.cpp
  LIBS macchia::core OpenImageIO::OpenImageIO)

macchia_add_test(render_tests
  SOURCES render/render_test.cpp render/cover_test.cpp render/compare_test.cpp
  LIBS macchia::render
  LABELS gl)

macchia_add_test(viewer_tests
  SOURCES viewer/viewer_test.cpp
  LIBS macchia::render
  LABELS gl)

# The window itself starts and draws frames under Xvfb.
add_test(NAME ViewerWindowSmokeUnderXvfb
  COMMAND xvfb-run -a -s "-screen 0 1280x720x24" $<TARGET_FILE:macchia> view
          ${PROJECT_SOURCE_DIR}/data_samples/haifa_carmel/scene.toml --frames 5 --size 640x360)
set_tests_properties(ViewerWindowSmokeUnderXvfb PROPERTIES LABELS gl TIMEOUT 300
  ENVIRONMENT "MACCHIA_CACHE_DIR=${MACCHIA_TEST_TMP}/stage-cache")

macchia_add_test(core_tests
  SOURCES core/scene_file_test.cpp core/georeference_test.cpp core/build_test.cpp
          core/bad_input_test.cpp core/classification_test.cpp core/texturing_test.cpp core/scattering_test.cpp
  LIBS macchia::core GDAL::GDAL)
# The stage cache test runs cmake/CodeHash.cmake itself.
target_compile_definitions(core_tests PRIVATE MACCHIA_CMAKE="${CMAKE_COMMAND}")
