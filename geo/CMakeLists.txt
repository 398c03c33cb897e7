# geo: rasters, georeferencing, the local frame, terrain parameters, the sun (GDAL,
# GeographicLib, libnova).
add_library(macchia_geo STATIC
  local_frame.cpp
  raster_source.cpp
  warp.cpp
  geotiff.cpp
  terrain_params.cpp
  noise.cpp
  synthetic_terrain.cpp
  hillshade.cpp
  contour.cpp
  geojson.cpp
  terrain_surface.cpp
  files.cpp
  rgb_image.cpp
  labelled_shapes.cpp
  point_layer.cpp
  gpkg_rtree.cpp
  solar.cpp
  utc_time.cpp
  horizon.cpp
  horizon_simd.cpp
  cpu_features.cpp
  atmosphere.cpp
  globe.cpp
  osm_extract.cpp
  rasterize.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/geo/osmconf.cpp
)
# GDAL's OSM driver reads our configuration (geo/osmconf.ini), compiled in.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/geo/osmconf.cpp
  COMMAND ${CMAKE_COMMAND} -DIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/osmconf.ini
          -DOUT_FILE=${CMAKE_CURRENT_BINARY_DIR}/generated/geo/osmconf.cpp
          -DNAMESPACE=macchia::geo -DNAME=osmconfText
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/osmconf.ini ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Compiling in geo/osmconf.ini")
target_include_directories(macchia_geo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(macchia_geo
  PUBLIC TBB::tbb
  PRIVATE GDAL::GDAL GeographicLib::GeographicLib libnova::nova SQLite::SQLite3)
macchia_target_settings(macchia_geo)
add_library(macchia::geo ALIAS macchia_geo)
# File formats and frame plumbing, not kernels: -O2 compiles them faster and
# changes no result (IEEE rules hold at every level; no -ffast-math).
set_source_files_properties(geotiff.cpp geojson.cpp raster_source.cpp local_frame.cpp files.cpp
  rgb_image.cpp labelled_shapes.cpp point_layer.cpp osm_extract.cpp PROPERTIES COMPILE_OPTIONS -O2)
