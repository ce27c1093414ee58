# valo as a library (docs/library.md): the facade <valo/valo.hpp> (valo::valo, which links every
# module) and the GoogleTest matchers <valo/testing.hpp> (valo::testing, built where GoogleTest is).
add_library(valo_valo valo.cpp)
add_library(valo::valo ALIAS valo_valo)
set_target_properties(valo_valo PROPERTIES EXPORT_NAME valo)
target_include_directories(valo_valo PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(valo_valo
  PUBLIC valo::scene valo::reference valo::realtime valo::compare valo::backend
  PRIVATE valo::options fmt::fmt)
if(VALO_GL)
  target_link_libraries(valo_valo PUBLIC valo::realtime_gl)
endif()

find_package(GTest CONFIG)
if(GTest_FOUND)
  add_library(valo_testing testing.cpp)
  add_library(valo::testing ALIAS valo_testing)
  set_target_properties(valo_testing PROPERTIES EXPORT_NAME testing)
  target_link_libraries(valo_testing PUBLIC valo::valo GTest::gmock PRIVATE valo::options fmt::fmt)
endif()
