# The core layer (src/): three libraries, each with one job —
#   macchia_core      the stages' algorithms and the bundle's file formats
#                     (weights, texturing, scatter, plant models, image/TOML I/O);
#   macchia_mesh      the terrain mesher and glTF writing (CGAL: here and in the
#                     pipeline's town layout, never in the renderer);
#   macchia_pipeline  the scene file, the stages run from it, the stage cache,
#                     the bundle writer (`macchia build`).
# app/ (its own CMakeLists, added after render/) is the CLI, viewer and editor.

# The stage cache keys hold a hash of everything that computes stage results,
# so a cache from another build (older sources, compiler, libraries) misses.
file(GLOB_RECURSE CODE_HASH_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/geo/*.cpp ${PROJECT_SOURCE_DIR}/geo/*.hpp ${PROJECT_SOURCE_DIR}/geo/CMakeLists.txt
  ${PROJECT_SOURCE_DIR}/classify/*.cpp ${PROJECT_SOURCE_DIR}/classify/*.hpp
  ${PROJECT_SOURCE_DIR}/classify/CMakeLists.txt
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt ${PROJECT_SOURCE_DIR}/cmake/MacchiaCompilerSettings.cmake)
# The app (CLI, viewer, editor) computes no stage results.
file(GLOB_RECURSE CODE_HASH_NOT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*)
if(CODE_HASH_NOT)
  list(REMOVE_ITEM CODE_HASH_SOURCES ${CODE_HASH_NOT})
endif()
# GeographicLib's CMake module gives no version; its Config.h has it.
find_file(GEOGRAPHICLIB_CONFIG_H GeographicLib/Config.h PATHS ${GeographicLib_INCLUDE_DIRS})
if(GEOGRAPHICLIB_CONFIG_H)
  list(APPEND CODE_HASH_SOURCES ${GEOGRAPHICLIB_CONFIG_H})
endif()
list(JOIN CODE_HASH_SOURCES "\n" CODE_HASH_LIST)
set(CODE_HASH_LIST_FILE ${CMAKE_CURRENT_BINARY_DIR}/generated/code_hash_sources.txt)
file(CONFIGURE OUTPUT ${CODE_HASH_LIST_FILE} CONTENT "${CODE_HASH_LIST}\n")
set(CODE_HASH_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/pipeline/code_hash.cpp)
set(CODE_HASH_EXTRA "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} \
GDAL ${GDAL_VERSION} OpenCV ${OpenCV_VERSION} CGAL ${CGAL_VERSION} \
TBB ${TBB_VERSION} OIIO ${OpenImageIO_VERSION}")
# In a file, so a new compiler or library version reruns the hash with any generator.
set(CODE_HASH_EXTRA_FILE ${CMAKE_CURRENT_BINARY_DIR}/generated/code_hash_versions.txt)
file(CONFIGURE OUTPUT ${CODE_HASH_EXTRA_FILE} CONTENT "${CODE_HASH_EXTRA}")
add_custom_command(
  OUTPUT ${CODE_HASH_CPP}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DLIST_FILE=${CODE_HASH_LIST_FILE}
          -DEXTRA_FILE=${CODE_HASH_EXTRA_FILE} -DOUT_FILE=${CODE_HASH_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/CodeHash.cmake
  DEPENDS ${CODE_HASH_SOURCES} ${CODE_HASH_LIST_FILE} ${CODE_HASH_EXTRA_FILE}
          ${PROJECT_SOURCE_DIR}/cmake/CodeHash.cmake
  COMMENT "Hashing the stage sources for the stage cache keys")

add_library(macchia_core STATIC
  io/toml_table.cpp
  io/image_file.cpp
  io/png_heightmap.cpp
  io/png_file.cpp
  io/exif.cpp
  io/output_bundle.cpp
  weights/curve.cpp
  weights/factor.cpp
  weights/parameters.cpp
  weights/weighting.cpp
  texturing/procedural_textures.cpp
  texturing/procedural_names.cpp
  texturing/texture_io.cpp
  texturing/splat.cpp
  texturing/albedo.cpp
  scatter/plants.cpp
  scatter/grass_scatter.cpp
  scatter/spatial_grid.cpp
  scatter/collision_scatter.cpp
  scatter/survival.cpp
  scatter/weight_grid.cpp
  scatter/plot.cpp
  scatter/cover_files.cpp
  scatter/crop_rows.cpp
  models/plant_models.cpp
  models/plant_textures.cpp
  models/species_params.cpp
  models/weber_penn.cpp
  town/buildings.cpp
  town/building_meshes.cpp
  town/footprints.cpp
  town/record_io.cpp
  town/roads.cpp
)
target_include_directories(macchia_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(macchia_core
  PUBLIC macchia::geo macchia::classify tomlplusplus::tomlplusplus
  PRIVATE OpenImageIO::OpenImageIO PNG::PNG opencv_core opencv_imgproc TBB::tbb)
macchia_target_settings(macchia_core)
add_library(macchia::core ALIAS macchia_core)

add_library(macchia_mesh STATIC
  mesh/mesher.cpp
  mesh/gltf_writer.cpp
  mesh/glb_builder.cpp
  mesh/meshopt_glb.cpp
)
target_include_directories(macchia_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(macchia_mesh
  PUBLIC macchia::geo
  PRIVATE nlohmann_json::nlohmann_json CGAL::CGAL TBB::tbb meshoptimizer::meshoptimizer)
macchia_target_settings(macchia_mesh)
add_library(macchia::mesh ALIAS macchia_mesh)

# The presets and the land-cover code tables are data files (scene/presets/),
# compiled in.
set(PRESET_CPP "")
foreach(data mediterranean:mediterraneanPresetText landcover_codes:landcoverCodesText
             osm_landuse:osmLanduseText)
  string(REPLACE ":" ";" data "${data}")
  list(GET data 0 stem)
  list(GET data 1 fn)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/scene/${stem}.cpp)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/scene/presets/${stem}.toml
            -DOUT_FILE=${out} -DNAMESPACE=macchia::scene -DNAME=${fn}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/presets/${stem}.toml
            ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    COMMENT "Compiling in scene/presets/${stem}.toml")
  list(APPEND PRESET_CPP ${out})
endforeach()

add_library(macchia_pipeline STATIC
  scene/scene_file.cpp
  scene/preset.cpp
  ${PRESET_CPP}
  scene/weights_reader.cpp
  stages/georeference.cpp
  stages/classification.cpp
  stages/dem_nodata.cpp
  stages/dem_holes.cpp
  stages/lakes.cpp
  stages/osm_shore.cpp
  stages/coast_fusion.cpp
  pipeline/shoreline_check.cpp
  pipeline/canopy_check.cpp
  stages/town.cpp
  stages/osm_buildings.cpp
  stages/footprint_mesh.cpp
  stages/osm_roads.cpp
  stages/osm_values.cpp
  pipeline/test_island.cpp
  stages/coastline.cpp
  stages/sky_view.cpp
  stages/texturing.cpp
  stages/scattering.cpp
  stages/meshing.cpp
  export/glb_parts.cpp
  export/scene_glb.cpp
  export/plant_inventory.cpp
  cache/stage_cache.cpp
  cache/stage_codec.cpp
  pipeline/stage_keys.cpp
  pipeline/previews.cpp
  pipeline/class_previews.cpp
  pipeline/outputs.cpp
  pipeline/report.cpp
  pipeline/accuracy_report.cpp
  pipeline/size_checks.cpp
  pipeline/build_estimate.cpp
  pipeline/tile_plan.cpp
  pipeline/tile_input.cpp
  pipeline/tile_build.cpp
  pipeline/init_scene.cpp
  pipeline/build.cpp
  ${CODE_HASH_CPP}
)
target_include_directories(macchia_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(macchia_pipeline
  PUBLIC macchia::core macchia::mesh nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO opencv_core opencv_imgproc TBB::tbb CGAL::CGAL)
macchia_target_settings(macchia_pipeline)
add_library(macchia::pipeline ALIAS macchia_pipeline)

# The weighting loops are selects over floats; GCC only if-converts (and so
# vectorises) them when FP operations may not trap. This changes no result: it
# is not -ffast-math (no reassociation, NaN and rounding rules kept).
set_source_files_properties(weights/weighting.cpp texturing/splat.cpp
  PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# File formats (images, TOML, EXIF, CSV, glTF) and plots, not kernels: -O2
# compiles them faster and changes no result.
set_source_files_properties(io/toml_table.cpp io/image_file.cpp io/exif.cpp io/output_bundle.cpp
  scatter/plot.cpp scatter/cover_files.cpp models/plant_models.cpp mesh/gltf_writer.cpp
  mesh/glb_builder.cpp PROPERTIES COMPILE_OPTIONS -O2)
