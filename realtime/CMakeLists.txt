# The software rasterizer, and what the GL and Vulkan backends share: the GLSL of
# realtime/shaders/, embedded into the binary at configure time, and its assembly per scene.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
set(_shaders lighting_interface.glsl lighting.glsl raster.vert raster.frag)
list(TRANSFORM _shaders PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/shaders/)
valo_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/realtime/shaders.hpp valo::realtime::shaders ${_shaders})

add_library(valo_realtime
  clipper.cpp
  rasterizer.cpp
  shader_program.cpp)
add_library(valo::realtime ALIAS valo_realtime)
target_include_directories(valo_realtime
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(valo_realtime
  PUBLIC valo::scene
  PRIVATE valo::options TBB::tbb fmt::fmt)
