add_library(valo_realtime
  clipper.cpp
  rasterizer.cpp)
add_library(valo::realtime ALIAS valo_realtime)
target_include_directories(valo_realtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_realtime
  PUBLIC valo::scene
  PRIVATE valo::options TBB::tbb fmt::fmt)
# realtime/lanes.hpp: OpenMP's simd directives only (no OpenMP runtime), and glibc's vector math
# library, whose powf the vectorized lighting calls.
target_compile_options(valo_realtime PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd>)
find_library(VALO_LIBMVEC mvec)
if(VALO_LIBMVEC)
  target_link_libraries(valo_realtime PRIVATE ${VALO_LIBMVEC})
endif()
