# The Vulkan backend: headless, Vulkan-Hpp's RAII types over a loader opened at run time
# (Debian: libvulkan-dev to build, libvulkan1 and a driver such as mesa-vulkan-drivers' lavapipe
# to run) and glslang's library for GLSL to SPIR-V (glslang-dev, spirv-tools). The only code that
# includes Vulkan or glslang.
add_library(valo_realtime_vulkan spirv_compiler.cpp vulkan_context.cpp vulkan_rasterizer.cpp)
add_library(valo::realtime_vulkan ALIAS valo_realtime_vulkan)
target_include_directories(valo_realtime_vulkan PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_include_directories(valo_realtime_vulkan SYSTEM PRIVATE ${VULKAN_RAII_INCLUDE})
target_link_libraries(valo_realtime_vulkan
  PUBLIC valo::realtime
  PRIVATE valo::options glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits fmt::fmt ${CMAKE_DL_LIBS})
target_compile_definitions(valo_realtime_vulkan PUBLIC VALO_HAS_VULKAN=1)
# glslang is built without RTTI (its default, and Debian's): UBSan's vptr checks of its classes
# would need typeinfo it does not have. (Not -fno-rtti: this file's inline vtables of valo's own
# classes, such as scene::InputError's, would then lack theirs.)
set_source_files_properties(spirv_compiler.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
