add_library(valo_reference
  agreement.cpp
  analytic_intersect.cpp
  coverage_ambiguity.cpp
  embree_scene.cpp
  reference.cpp)
add_library(valo::reference ALIAS valo_reference)
target_include_directories(valo_reference PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_reference
  PUBLIC valo::scene
  PRIVATE valo::options embree TBB::tbb fmt::fmt)
