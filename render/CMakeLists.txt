# render: the OpenGL renderer that draws a built bundle (EGL offscreen; the
# viewer window in src/app shares it).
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

# The renderer: draws a bundle (links the bundle layer, never the pipeline).
add_library(macchia_render STATIC
  renderer.cpp
  cover_selection.cpp
  cover_renderer.cpp
  building_renderer.cpp
  footprint_renderer.cpp
  road_renderer.cpp
  mesh_chunks.cpp
  region_pager.cpp
  shadow_cascades.cpp
  ${SHADER_HEADER}
)
target_include_directories(macchia_render PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(macchia_render PUBLIC macchia::bundle macchia_gl glm::glm)
macchia_target_settings(macchia_render)
add_library(macchia::render ALIAS macchia_render)
