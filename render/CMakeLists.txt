# render: the OpenGL renderer that draws a built scene (EGL offscreen; the
# GLFW window of the viewer shares it).
file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*)
set(SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/render/shader_sources.hpp)
add_custom_command(
  OUTPUT ${SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSRC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders -DOUT_FILE=${SHADER_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding shaders")

# The GL base alone (EGL offscreen context, GL object helpers): all that
# render-bench needs, so it can run where nothing else of Macchia is built.
add_library(macchia_gl STATIC gl_context.cpp gl_util.cpp)
target_include_directories(macchia_gl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(macchia_gl PUBLIC PkgConfig::epoxy OpenGL::EGL)
macchia_target_settings(macchia_gl)

find_package(TinyGLTF CONFIG REQUIRED)
add_library(macchia_render STATIC
  bundle.cpp
  camera.cpp
  renderer.cpp
  cover_selection.cpp
  cover_renderer.cpp
  camera_controller.cpp
  viewer_app.cpp
  photo_compare.cpp
  walkthrough.cpp
  ${SHADER_HEADER}
)
target_include_directories(macchia_render PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(macchia_render
  PUBLIC macchia::core macchia_gl glm::glm
  PRIVATE nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO GDAL::GDAL)
macchia_target_settings(macchia_render)
add_library(macchia::render ALIAS macchia_render)

# The window: GLFW + Dear ImGui on the same renderer.
add_library(macchia_viewer STATIC viewer_window.cpp)
target_include_directories(macchia_viewer PRIVATE /usr/include/imgui/backends)
target_link_libraries(macchia_viewer PUBLIC macchia_render PRIVATE glfw PkgConfig::imgui)
macchia_target_settings(macchia_viewer)
