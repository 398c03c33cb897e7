# The core pipeline stages as a library, and the `macchia` executable in app/.

# The stage cache keys hold a hash of everything that computes stage results,
# so a cache from another build (older sources, compiler, libraries) misses.
file(GLOB_RECURSE CODE_HASH_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/geo/*.cpp ${PROJECT_SOURCE_DIR}/geo/*.hpp ${PROJECT_SOURCE_DIR}/geo/CMakeLists.txt
  ${PROJECT_SOURCE_DIR}/classify/*.cpp ${PROJECT_SOURCE_DIR}/classify/*.hpp
  ${PROJECT_SOURCE_DIR}/classify/CMakeLists.txt
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt ${PROJECT_SOURCE_DIR}/cmake/MacchiaCompilerSettings.cmake)
# The app and the editor compute no stage results.
file(GLOB_RECURSE CODE_HASH_NOT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*
  ${CMAKE_CURRENT_SOURCE_DIR}/editor/*)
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
  scene/toml_reader.cpp
  scene/scene_file.cpp
  stages/georeference.cpp
  stages/classification.cpp
  stages/coastline.cpp
  stages/texturing.cpp
  weights/curve.cpp
  weights/factor.cpp
  weights/parameters.cpp
  weights/weighting.cpp
  texturing/procedural_textures.cpp
  texturing/texture_io.cpp
  texturing/splat.cpp
  scene/weights_reader.cpp
  scatter/plants.cpp
  scatter/grass_scatter.cpp
  scatter/spatial_grid.cpp
  scatter/collision_scatter.cpp
  scatter/survival.cpp
  scatter/plot.cpp
  scatter/cover_files.cpp
  stages/scattering.cpp
  mesh/mesher.cpp
  mesh/gltf_writer.cpp
  mesh/glb_builder.cpp
  stages/meshing.cpp
  models/plant_models.cpp
  editor/scene_editor.cpp
  export/scene_glb.cpp
  cache/stage_cache.cpp
  cache/stage_codec.cpp
  pipeline/stage_keys.cpp
  io/image_file.cpp
  io/exif.cpp
  io/output_bundle.cpp
  pipeline/previews.cpp
  pipeline/outputs.cpp
  pipeline/report.cpp
  pipeline/build.cpp
  ${CODE_HASH_CPP}
)
target_include_directories(macchia_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(macchia_core
  PUBLIC macchia::geo macchia::classify tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO opencv_core opencv_imgproc CGAL::CGAL)
macchia_target_settings(macchia_core)
add_library(macchia::core ALIAS macchia_core)

add_executable(macchia
  app/main.cpp
  app/progress_line.cpp
  app/cmd_info.cpp
  app/cmd_build.cpp
  app/cmd_classify.cpp
  app/cmd_mesh.cpp
  app/cmd_render.cpp
  app/cmd_view.cpp
  app/cmd_compare.cpp
  app/cmd_walk.cpp
  app/scene_or_bundle.cpp
)
target_link_libraries(macchia PRIVATE macchia::core macchia::render macchia_viewer CLI11::CLI11)
macchia_target_settings(macchia)
# build/macchia, as the README promises.
set_target_properties(macchia PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The weighting loops are selects over floats; GCC only if-converts (and so
# vectorises) them when FP operations may not trap. This changes no result: it
# is not -ffast-math (no reassociation, NaN and rounding rules kept).
set_source_files_properties(weights/weighting.cpp texturing/splat.cpp
  PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
