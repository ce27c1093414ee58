# The realtime backends by name (soft, gl, vulkan), for the suite and the studies.
add_library(valo_backend realtime_backend.cpp)
add_library(valo::backend ALIAS valo_backend)
target_include_directories(valo_backend PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(valo_backend PUBLIC valo::realtime valo::reference PRIVATE valo::options fmt::fmt)
if(VALO_GL)
  target_link_libraries(valo_backend PRIVATE valo::realtime_gl)
endif()
if(VALO_VULKAN)
  target_link_libraries(valo_backend PRIVATE valo::realtime_vulkan)
endif()

if(NOT VALO_BUILD_APP)
  return()
endif()

add_subdirectory(web)
add_subdirectory(export)
add_subdirectory(suite)
add_subdirectory(studies)

add_executable(valo
  main.cpp
  baseline_command.cpp
  bench_command.cpp
  cache_command.cpp
  cli.cpp
  compare_command.cpp
  demo_command.cpp
  export_command.cpp
  figures_command.cpp
  raster_command.cpp
  reference_command.cpp
  scene_info_command.cpp
  stress_command.cpp
  suite_command.cpp)
target_include_directories(valo PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(valo PRIVATE VALO_VERSION="${PROJECT_VERSION}" VALO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(valo PRIVATE valo::scene valo::reference valo::realtime valo::compare valo::backend valo::export valo::suite valo::studies valo::options CLI11::CLI11 fmt::fmt TBB::tbb)
if(VALO_GL)
  target_link_libraries(valo PRIVATE valo::realtime_gl)
endif()
# The command line beside the libraries (cmake/Install.cmake). It finds data/ through --data or
# the source tree it was built from.
install(TARGETS valo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Installed, it finds OpenImageIO's module (scene/oiio_module.hpp) in the installed library folder.
file(RELATIVE_PATH _valo_to_module ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${VALO_OIIO_MODULE_DIR})
set_target_properties(valo PROPERTIES INSTALL_RPATH "$ORIGIN/${_valo_to_module}")
