# `cmake --install BUILD --prefix P`: valo's libraries, their headers under P/include/valo/<module>/
# (and the facade's as <valo/...>), and the CMake package P/lib/cmake/valo, so that another project's
# find_package(valo 0.2 CONFIG REQUIRED) gives it valo::scene, valo::reference, valo::realtime,
# valo::realtime_gl and valo::realtime_vulkan (when built), valo::compare, valo::testing (when GoogleTest was found) and
# valo::valo (docs/library.md).
include(CMakePackageConfigHelpers)

foreach(_module scene reference realtime compare options backend)
  set_target_properties(valo_${_module} PROPERTIES EXPORT_NAME ${_module})
endforeach()
set(_valo_targets valo_options valo_scene valo_reference valo_realtime valo_compare valo_backend valo_valo)
if(VALO_GL)
  set_target_properties(valo_realtime_gl PROPERTIES EXPORT_NAME realtime_gl)
  list(APPEND _valo_targets valo_realtime_gl)
endif()
if(VALO_VULKAN)
  set_target_properties(valo_realtime_vulkan PROPERTIES EXPORT_NAME realtime_vulkan)
  list(APPEND _valo_targets valo_realtime_vulkan)
endif()
set(VALO_HAS_TESTING OFF)
if(TARGET valo_testing)
  list(APPEND _valo_targets valo_testing)
  set(VALO_HAS_TESTING ON)
endif()

# Modules include each other as "scene/scene.hpp"; the facade is included as <valo/valo.hpp>.
install(TARGETS ${_valo_targets} EXPORT valoTargets
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/valo ${CMAKE_INSTALL_INCLUDEDIR})
# OpenImageIO's module, which valo::scene opens at run time (scene/oiio_module.hpp): not linked,
# so not exported.
install(TARGETS valo_oiio LIBRARY DESTINATION ${VALO_OIIO_MODULE_DIR})
foreach(_module scene reference realtime compare)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/valo/${_module}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/app/realtime_backend.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/valo/app)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/library/valo/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/valo
        FILES_MATCHING PATTERN "*.hpp")

set(_valo_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/valo)
install(EXPORT valoTargets NAMESPACE valo:: DESTINATION ${_valo_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/valoConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/valoConfig.cmake INSTALL_DESTINATION ${_valo_cmake_dir})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/valoConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/valoConfig.cmake ${PROJECT_BINARY_DIR}/valoConfigVersion.cmake
        DESTINATION ${_valo_cmake_dir})
