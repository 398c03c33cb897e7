# bundle: a built scene read back — grids, terrain tiles, plants, the camera
# resolved on it, walk paths, a photo's camera. No GL, no scene parser, no CGAL:
# the renderer and the app both stand on it.
find_package(TinyGLTF CONFIG REQUIRED)
add_library(macchia_bundle STATIC
  bundle.cpp
  merged_bundle.cpp
  camera.cpp
  camera_clearance.cpp
  walk_path.cpp
  photo_camera.cpp
  water_surfaces.cpp
  tiny_gltf_impl.cpp
)
target_include_directories(macchia_bundle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(macchia_bundle
  PUBLIC macchia::core macchia::geo glm::glm
  PRIVATE nlohmann_json::nlohmann_json GDAL::GDAL)
macchia_target_settings(macchia_bundle)
add_library(macchia::bundle ALIAS macchia_bundle)
# tinygltf's parser reads a bundle's small JSON chunk; its binary chunks are
# copied as they are: -O1 makes no measurable difference to loading and
# halves its compile time.
set_source_files_properties(tiny_gltf_impl.cpp PROPERTIES COMPILE_OPTIONS -O1)
