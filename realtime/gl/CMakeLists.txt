# The OpenGL backend: headless EGL + libepoxy (Debian: libepoxy-dev, libegl-dev; Mesa's
# libegl-mesa0 and libgl1-mesa-dri at run time). The only code that includes EGL or GL.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
set(_shaders ${CMAKE_CURRENT_SOURCE_DIR}/shaders/lighting_interface.glsl ${CMAKE_CURRENT_SOURCE_DIR}/shaders/lighting.glsl ${CMAKE_CURRENT_SOURCE_DIR}/shaders/raster.vert
             ${CMAKE_CURRENT_SOURCE_DIR}/shaders/raster.frag)
valo_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/realtime/gl/shaders.hpp valo::realtime::gl::shaders ${_shaders})

add_library(valo_realtime_gl gl_context.cpp gl_rasterizer.cpp)
add_library(valo::realtime_gl ALIAS valo_realtime_gl)
target_include_directories(valo_realtime_gl
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(valo_realtime_gl
  PUBLIC valo::realtime
  PRIVATE valo::options PkgConfig::EPOXY fmt::fmt)
target_compile_definitions(valo_realtime_gl PUBLIC VALO_HAS_GL=1)
