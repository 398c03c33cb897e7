# The test suite (GoogleTest via ctest). Tests mirror the modules; tests that
# need an OpenGL context carry the "gl" label so a machine without GL can skip
# them (ctest -LE gl); CI runs them all.

set(MACCHIA_TEST_ROOT ${CMAKE_CURRENT_BINARY_DIR})
set(MACCHIA_TEST_TMP ${MACCHIA_TEST_ROOT}/tmp)
set(MACCHIA_TEST_HOME ${MACCHIA_TEST_ROOT}/home)
# The sample built once per test run (the fixture below), read by every test
# that only looks at it.
set(MACCHIA_SAMPLE_BUNDLE ${MACCHIA_TEST_ROOT}/sample-bundle/haifa)
# The Monaco sample (OpenStreetMap's town over SRTM), built once the same way.
set(MACCHIA_MONACO_BUNDLE ${MACCHIA_TEST_ROOT}/sample-bundle/monaco)
file(MAKE_DIRECTORY ${MACCHIA_TEST_TMP} ${MACCHIA_TEST_TMP}/system)
# Tests run with HOME, caches and TMPDIR here (support/test_env.cpp); plain
# ctest tests (not GoogleTest binaries) get the same through this environment.
set(MACCHIA_TEST_ENV
  HOME=${MACCHIA_TEST_HOME} XDG_CACHE_HOME=${MACCHIA_TEST_HOME}/.cache
  MESA_SHADER_CACHE_DIR=${MACCHIA_TEST_ROOT}/mesa-shader-cache TMPDIR=${MACCHIA_TEST_TMP}/system
  MACCHIA_CACHE_DIR=${MACCHIA_TEST_TMP}/stage-cache GDAL_PAM_ENABLED=NO)

add_library(macchia_test_support STATIC support/test_support.cpp support/gltf_check.cpp support/image_compare.cpp
  support/dem_edit.cpp support/osm_support.cpp support/slurm_cluster.cpp)
target_include_directories(macchia_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(macchia_test_support PUBLIC
  MACCHIA_SAMPLES="${PROJECT_SOURCE_DIR}/data_samples"
  MACCHIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MACCHIA_TEST_ROOT="${MACCHIA_TEST_ROOT}"
  MACCHIA_TEST_TMP="${MACCHIA_TEST_TMP}"
  MACCHIA_SAMPLE_BUNDLE="${MACCHIA_SAMPLE_BUNDLE}"
  MACCHIA_MONACO_BUNDLE="${MACCHIA_MONACO_BUNDLE}"
  MACCHIA_EXE="$<TARGET_FILE:macchia>")
target_link_libraries(macchia_test_support PUBLIC GTest::gtest nlohmann_json::nlohmann_json macchia::pipeline
  PRIVATE GDAL::GDAL)
add_dependencies(macchia_test_support macchia)
macchia_target_settings(macchia_test_support)
# Test code is glue around the libraries (built -O3): -O1 halves its code
# generation time and runs as fast where it matters.
target_compile_options(macchia_test_support PRIVATE -O1)
# One precompiled header for every test executable: GoogleTest and nlohmann/json
# are in nearly every test file and take seconds each to parse.
target_precompile_headers(macchia_test_support PRIVATE <gtest/gtest.h> <nlohmann/json.hpp>
  <filesystem> <string> <vector> <map> <cmath>)

# HOME and the caches under the build tree, before main: compiled once, linked
# into every test executable.
add_library(macchia_test_env OBJECT support/test_env.cpp)
target_compile_definitions(macchia_test_env PRIVATE MACCHIA_TEST_ROOT="${MACCHIA_TEST_ROOT}")
macchia_target_settings(macchia_test_env)

# Two fixtures. "home": its setup empties HOME, its cleanup (after every test
# that requires it) checks that HOME is still empty. "sample": its setup builds
# the sample bundle once (after "home" is set up), its cleanup checks HOME again
# after every test that reads the bundle. Every test requires one of them, so
# no test, GL ones included, can write to the home or the user's cache unseen.
add_test(NAME Fixture.emptyHome
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${MACCHIA_TEST_HOME})
add_test(NAME Fixture.sampleBundle
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:macchia>
          -DSCENE=${PROJECT_SOURCE_DIR}/data_samples/haifa_carmel/scene.toml
          -DBUNDLE=${MACCHIA_SAMPLE_BUNDLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/fixture_setup.cmake)
add_test(NAME Fixture.monacoBundle
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:macchia>
          -DSCENE=${PROJECT_SOURCE_DIR}/data_samples/monaco_osm/scene.toml
          -DBUNDLE=${MACCHIA_MONACO_BUNDLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/fixture_setup.cmake)
set_tests_properties(Fixture.monacoBundle PROPERTIES FIXTURES_SETUP monaco FIXTURES_REQUIRED home
  ENVIRONMENT "${MACCHIA_TEST_ENV}" COST 30)
foreach(f home sample monaco)
  add_test(NAME Fixture.homeStayedEmptyAfter_${f}
    COMMAND ${CMAKE_COMMAND} -DHOME_DIR=${MACCHIA_TEST_HOME}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/support/fixture_cleanup.cmake)
  set_tests_properties(Fixture.homeStayedEmptyAfter_${f} PROPERTIES FIXTURES_CLEANUP ${f})
endforeach()
set_tests_properties(Fixture.emptyHome PROPERTIES FIXTURES_SETUP home)
set_tests_properties(Fixture.sampleBundle PROPERTIES FIXTURES_SETUP sample FIXTURES_REQUIRED home
  ENVIRONMENT "${MACCHIA_TEST_ENV}")

# macchia_add_test(NAME SOURCES... [LIBS ...] [LABELS ...])
# FIXTURE: home (the default), or the bundles the tests read: sample, monaco
# (a list: "sample;monaco").
function(macchia_add_test name)
  cmake_parse_arguments(T "" "" "FIXTURE;SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_FIXTURE)
    set(T_FIXTURE home)
  endif()
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:macchia_test_env>)
  target_link_libraries(${name} PRIVATE macchia_test_support GTest::gtest_main ${T_LIBS})
  target_compile_options(${name} PRIVATE -O1)
  target_precompile_headers(${name} REUSE_FROM macchia_test_support)
  macchia_target_settings(${name})
  # One ctest test per GoogleTest suite, each in its own process: a process
  # costs ~0.4 s before main (GDAL's 260 shared libraries) and a GL test's
  # sample bundle ~2 s to load, so a suite's tests share them. The suites are
  # read from the sources; a last test runs whatever no suite test named (none,
  # normally), so no test can be missed.
  set(suites "")
  foreach(src ${T_SOURCES})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${src} lines REGEX "^TEST(_F)?\\([A-Za-z0-9_]+,")
    foreach(line ${lines})
      string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
      list(APPEND suites ${suite})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES suites)
  set(rest "")
  foreach(suite ${suites})
    add_test(NAME ${name}.${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    list(APPEND rest "${suite}.*")
    list(APPEND added ${name}.${suite})
  endforeach()
  list(JOIN rest ":" rest)
  add_test(NAME ${name}.unlisted COMMAND ${name} --gtest_filter=-${rest})
  list(APPEND added ${name}.unlisted)
  set_tests_properties(${added} PROPERTIES FIXTURES_REQUIRED "${T_FIXTURE}" TIMEOUT 900)
  # A fresh build folder has no timings yet: the slow suites (seconds measured on
  # the 2-core machine) start first, so none is left running alone at the end.
  foreach(slow StageCache:28 Build:20 Cli:18 Compare:20 HostileInput:15 Walk:17 Editor:15
          TilesBrowser:190 RenderCommand:14 Render:13 Output:12 CoverRender:10 Viewer:9)
    string(REPLACE ":" ";" slow "${slow}")
    list(GET slow 0 suite)
    list(GET slow 1 cost)
    if(TEST ${name}.${suite})
      set_tests_properties(${name}.${suite} PROPERTIES COST ${cost})
    endif()
  endforeach()
  if(T_LABELS)
    set_tests_properties(${added} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

macchia_add_test(geo_tests
  SOURCES geo/local_frame_test.cpp geo/raster_source_test.cpp geo/terrain_params_test.cpp
          geo/synthetic_terrain_test.cpp geo/terrain_surface_test.cpp geo/solar_test.cpp
          geo/horizon_test.cpp geo/atmosphere_test.cpp geo/gpkg_rtree_test.cpp geo/osm_extract_test.cpp
  LIBS macchia::geo GDAL::GDAL GeographicLib::GeographicLib)

macchia_add_test(classify_tests
  SOURCES classify/classifier_test.cpp classify/haze_test.cpp classify/coast_test.cpp classify/sky_test.cpp
  LIBS macchia::classify opencv_core opencv_imgproc)

macchia_add_test(weights_tests
  SOURCES weights/weights_test.cpp
  LIBS macchia::pipeline)

macchia_add_test(scatter_tests
  SOURCES scatter/scatter_test.cpp
  LIBS macchia::pipeline TBB::tbb)

macchia_add_test(models_tests
  SOURCES models/plant_models_test.cpp
  LIBS macchia::pipeline ${OpenCV_LIBS})

find_package(TinyGLTF CONFIG REQUIRED)
macchia_add_test(mesh_tests FIXTURE sample
  SOURCES mesh/mesh_test.cpp mesh/blender_import_test.cpp
  LIBS macchia::pipeline macchia::bundle OpenImageIO::OpenImageIO PNG::PNG GDAL::GDAL)

macchia_add_test(render_tests FIXTURE sample monaco
  SOURCES render/render_test.cpp render/cover_test.cpp render/compare_test.cpp
          render/region_pager_test.cpp render/nadir_colour_test.cpp render/shadow_test.cpp
          render/water_render_test.cpp render/osm_render_test.cpp
  LIBS macchia::app ${OpenCV_LIBS} GDAL::GDAL
  LABELS gl)

macchia_add_test(viewer_tests FIXTURE sample
  SOURCES viewer/viewer_test.cpp
  LIBS macchia::app
  LABELS gl)

# The window itself starts and draws frames under Xvfb, with the editor's panel:
# on the light sample (test_support.hpp), written here at configure time.
file(READ ${PROJECT_SOURCE_DIR}/data_samples/haifa_carmel/scene.toml LIGHT_SCENE)
foreach(f srtm3_tiles/N32E034.hgt srtm3_tiles/N32E035.hgt landsat8_rgb.tif
          labels/reference_shoreline.geojson)
  string(REPLACE "\"${f}\"" "\"${PROJECT_SOURCE_DIR}/data_samples/haifa_carmel/${f}\"" LIGHT_SCENE
                 "${LIGHT_SCENE}")
endforeach()
string(REPLACE "[frame]\n" "[frame]\nextent_lonlat = [34.94, 32.80, 34.975, 32.83]\n" LIGHT_SCENE
               "${LIGHT_SCENE}")
string(REPLACE "texture_size = 512" "texture_size = 128" LIGHT_SCENE "${LIGHT_SCENE}")
file(CONFIGURE OUTPUT ${MACCHIA_TEST_ROOT}/light-sample/scene.toml CONTENT "${LIGHT_SCENE}" @ONLY)
add_test(NAME ViewerWindowSmokeUnderXvfb
  COMMAND xvfb-run -a -s "-screen 0 1280x720x24" $<TARGET_FILE:macchia> view
          ${MACCHIA_TEST_ROOT}/light-sample/scene.toml --frames 5 --size 640x360)
set_tests_properties(ViewerWindowSmokeUnderXvfb PROPERTIES LABELS gl TIMEOUT 300
  FIXTURES_REQUIRED sample ENVIRONMENT "${MACCHIA_TEST_ENV}")

# The sample's plant inventory passes GDAL's GeoPackage validator (python3-gdal).
add_test(NAME GeoPackage.sampleInventoryPassesGdalsValidator
  COMMAND /usr/bin/python3 -m osgeo_utils.samples.validate_gpkg
          ${MACCHIA_TEST_ROOT}/sample-bundle/haifa/plants.gpkg)
set_tests_properties(GeoPackage.sampleInventoryPassesGdalsValidator PROPERTIES
  FIXTURES_REQUIRED sample ENVIRONMENT "${MACCHIA_TEST_ENV}")

macchia_add_test(core_tests FIXTURE sample monaco
  SOURCES core/scene_file_test.cpp core/georeference_test.cpp core/build_test.cpp core/stage_keys_test.cpp core/cli_test.cpp core/bundle_test.cpp core/output_test.cpp core/hostile_input_test.cpp core/dem_nodata_test.cpp core/sea_nodata_cases_test.cpp core/lakes_test.cpp core/preset_test.cpp core/build_estimate_test.cpp core/fuzz_regressions_test.cpp core/trained_classification_test.cpp core/coast_fusion_test.cpp core/test_island_test.cpp
          core/bad_input_test.cpp core/canopy_test.cpp core/town_test.cpp core/classification_test.cpp core/texturing_test.cpp core/scattering_test.cpp
          core/png_file_test.cpp core/landcover_test.cpp core/init_test.cpp core/osm_test.cpp core/osm_buildings_test.cpp core/osm_roads_test.cpp core/crops_test.cpp core/slurm_cluster_test.cpp core/tile_plan_test.cpp core/tile_build_test.cpp core/tile_run_test.cpp core/merged_bundle_test.cpp
  LIBS macchia::pipeline macchia::bundle GDAL::GDAL OpenImageIO::OpenImageIO)
# The stage cache test runs cmake/CodeHash.cmake itself.
target_compile_definitions(core_tests PRIVATE MACCHIA_CMAKE="${CMAKE_COMMAND}")

# The layers (docs/development.md): no include goes up, and the check itself
# fails on a tree that has one.
add_test(NAME Layers.noLowerLayerIncludesAHigherOne
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME Layers.theCheckFailsOnAnUpwardInclude
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/support/layer_violation
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
set_tests_properties(Layers.theCheckFailsOnAnUpwardInclude PROPERTIES WILL_FAIL TRUE)

# macchia export-tiles: the tileset, its glTF, and its page in headless Chromium.
macchia_add_test(tiles_tests FIXTURE sample monaco
  SOURCES tiles/tiles_test.cpp tiles/browser_test.cpp tiles/tiles_support.cpp
  LIBS macchia::app macchia::tiles ${OpenCV_LIBS} GDAL::GDAL
  LABELS gl)

