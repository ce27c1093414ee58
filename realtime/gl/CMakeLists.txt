# The OpenGL backend: headless EGL + libepoxy (Debian: libepoxy-dev, libegl-dev; Mesa's
# libegl-mesa0 and libgl1-mesa-dri at run time). The only code that includes EGL or GL.
add_library(valo_realtime_gl gl_context.cpp gl_rasterizer.cpp)
add_library(valo::realtime_gl ALIAS valo_realtime_gl)
target_include_directories(valo_realtime_gl PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_realtime_gl
  PUBLIC valo::realtime
  PRIVATE valo::options PkgConfig::EPOXY fmt::fmt)
target_compile_definitions(valo_realtime_gl PUBLIC VALO_HAS_GL=1)
