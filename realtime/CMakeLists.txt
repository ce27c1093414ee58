add_library(valo_realtime
  clipper.cpp
  rasterizer.cpp)
add_library(valo::realtime ALIAS valo_realtime)
target_include_directories(valo_realtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_realtime
  PUBLIC valo::scene
  PRIVATE valo::options TBB::tbb fmt::fmt)
