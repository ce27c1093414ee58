add_library(valo_compare
  compare.cpp
  error_stats.cpp
  flip.cpp
  gate.cpp
  heatmap.cpp
  image_pair.cpp
  ssim.cpp)
add_library(valo::compare ALIAS valo_compare)
target_include_directories(valo_compare PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_compare
  PUBLIC valo::scene nlohmann_json::nlohmann_json
  PRIVATE valo::options TBB::tbb fmt::fmt)
