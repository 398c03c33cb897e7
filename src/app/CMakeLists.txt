# The app layer: the only place that runs the pipeline and the renderer
# together — the CLI, the viewer window and its live editor, walkthrough
# videos, photo comparison.
add_library(macchia_app STATIC
  editor/scene_editor.cpp
  viewer/camera_controller.cpp
  viewer/viewer_app.cpp
  viewer/viewer_window.cpp
  walk_video.cpp
  photo_compare.cpp
  scene_or_bundle.cpp
  progress_line.cpp
)
target_include_directories(macchia_app PUBLIC ${PROJECT_SOURCE_DIR}/src PRIVATE /usr/include/imgui/backends)
target_link_libraries(macchia_app
  PUBLIC macchia::pipeline macchia::bundle macchia::render
  PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO glfw PkgConfig::imgui)
macchia_target_settings(macchia_app)
add_library(macchia::app ALIAS macchia_app)

add_executable(macchia_program
  main.cpp
  cli_run.cpp
  cli_options.cpp
  cmd_info.cpp
  cmd_scene.cpp
  cmd_init.cpp
  cmd_build.cpp
  cmd_classify.cpp
  cmd_mesh.cpp
  mesh_raster_input.cpp
  cmd_render.cpp
  cmd_view.cpp
  cmd_compare.cpp
  cmd_test_island.cpp
  cmd_plan.cpp
  cmd_run.cpp
  tiled_run.cpp
  tiled_engine.cpp
  tiled_local.cpp
  tiled_slurm.cpp
  tiled_task.cpp
  tiled_merge.cpp
  child_process.cpp
  cmd_walk.cpp
  cmd_export_tiles.cpp
)
target_link_libraries(macchia_program PRIVATE macchia::app macchia::tiles CLI11::CLI11 GDAL::GDAL)
# CLI11 is header-only and generates its inline code in every file that uses
# it: the subcommands compile as one unit (and its headers are parsed once).
set_target_properties(macchia_program PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
target_precompile_headers(macchia_program PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <filesystem> <string>)
macchia_target_settings(macchia_program)
set_target_properties(macchia_program PROPERTIES OUTPUT_NAME macchia-app
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `macchia mesh` as its own program (mesh_main.cpp): the mesher, TBB,
# meshoptimizer and libpng only. --as-needed keeps the libraries the static
# layers name but this program never calls (GDAL, OpenImageIO, OpenCV) out of
# its dynamic section; a test checks they stay out.
add_executable(macchia_mesh_program mesh_main.cpp cli_run.cpp cmd_mesh.cpp)
target_link_libraries(macchia_mesh_program PRIVATE macchia::mesh macchia::core CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_link_options(macchia_mesh_program PRIVATE LINKER:--as-needed)
macchia_target_settings(macchia_mesh_program)
set_target_properties(macchia_mesh_program PROPERTIES OUTPUT_NAME macchia-mesh
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `macchia classify` as its own program (classify_main.cpp): GDAL, OpenCV
# and libpng, no OpenImageIO, GL or CGAL (checked by a test, as for mesh).
add_executable(macchia_classify_program classify_main.cpp cli_run.cpp cmd_classify.cpp)
target_link_libraries(macchia_classify_program PRIVATE macchia::pipeline CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_link_options(macchia_classify_program PRIVATE LINKER:--as-needed)
macchia_target_settings(macchia_classify_program)
set_target_properties(macchia_classify_program PROPERTIES OUTPUT_NAME macchia-classify
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# `macchia`: a launcher with no libraries of its own. It answers --version and
# runs macchia-app beside it for everything else (launcher.cpp), so a
# version query does not load the 270 shared objects the program needs.
add_executable(macchia launcher.cpp)
target_include_directories(macchia PRIVATE ${PROJECT_SOURCE_DIR}/src)
macchia_target_settings(macchia)
add_dependencies(macchia macchia_program macchia_mesh_program macchia_classify_program)
# build/macchia, as the README promises.
set_target_properties(macchia PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
