# tiles: a built bundle as an OGC 3D Tiles 1.1 tileset and the offline page
# that shows it (`macchia export-tiles`). No GL: contents are glTF written
# from the bundle, placed on the globe with GeographicLib and the EGM96 geoid.
add_library(macchia_tiles STATIC
  terrain_tree.cpp
  tile_content.cpp
  web_assets.cpp
  export_tiles.cpp
)
target_include_directories(macchia_tiles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(macchia_tiles
  PUBLIC macchia::bundle macchia::pipeline nlohmann_json::nlohmann_json
  PRIVATE meshoptimizer::meshoptimizer TBB::tbb opencv_core opencv_imgproc glm::glm)
# The page's sources and the renderer npm installs (scripts/install-deps):
# copied into every tileset, never fetched at run time.
target_compile_definitions(macchia_tiles PRIVATE
  MACCHIA_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web"
  MACCHIA_WEB_MODULES="${PROJECT_SOURCE_DIR}/tools/web-viewer/node_modules")
macchia_target_settings(macchia_tiles)
add_library(macchia::tiles ALIAS macchia_tiles)
