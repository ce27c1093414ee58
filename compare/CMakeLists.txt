add_library(valo_compare
  bias_test.cpp
  compare.cpp
  error_histogram.cpp
  error_stats.cpp
  flip.cpp
  gate.cpp
  heatmap.cpp
  image_pair.cpp
  local_error.cpp
  metrics.cpp
  position_deviation.cpp
  ssim.cpp)
add_library(valo::compare ALIAS valo_compare)
target_include_directories(valo_compare PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_compare
  PUBLIC valo::scene nlohmann_json::nlohmann_json
  PRIVATE valo::options TBB::tbb fmt::fmt)
# FP exceptions are never inspected: with them off the per-pixel colour pipeline's selects
# (clamps, CIELAB's two-piece f, the exposure remap) need no branches and the loops vectorize.
# No value changes (no reassociation, no finite-math assumptions).
target_compile_options(valo_compare PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>)
