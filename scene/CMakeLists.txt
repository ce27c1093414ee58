add_library(valo_scene
  atomic_file.cpp
  camera.cpp
  data_path.cpp
  exr_reader.cpp
  image.cpp
  image_draw.cpp
  image_io.cpp
  isa.cpp
  json_reader.cpp
  lighting_kernel.cpp
  mesh.cpp
  mesh_import.cpp
  mesh_topology.cpp
  oiio_loader.cpp
  scene.cpp
  scene_file.cpp
  scene_info.cpp
  shape.cpp
  tessellation.cpp
  transform.cpp
  vertex_normals.cpp
  weld.cpp)
add_library(valo::scene ALIAS valo_scene)

# OpenImageIO's calls, a module of their own that valo_scene opens when an image first needs it
# (scene/oiio_module.hpp): its 260 libraries are loaded then, not at every program's start.
add_library(valo_oiio MODULE oiio_module.cpp)
target_include_directories(valo_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_oiio PRIVATE valo::options OpenImageIO::OpenImageIO)
set_target_properties(valo_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
valo_loader_first(valo_oiio)
add_dependencies(valo_scene valo_oiio)
# The module by name through the program's run path, then where this build made it
# (scene/oiio_loader.cpp). A program linking the installed valo::scene gets the installed module's
# folder in its run path; the valo program gets it relative to itself (app/CMakeLists.txt).
target_compile_definitions(valo_scene PRIVATE VALO_OIIO_MODULE_NAME="$<TARGET_FILE_NAME:valo_oiio>"
                                              VALO_OIIO_MODULE_BUILD_PATH="$<TARGET_FILE:valo_oiio>")
target_link_options(valo_scene INTERFACE $<INSTALL_INTERFACE:LINKER:-rpath,$<INSTALL_PREFIX>/${VALO_OIIO_MODULE_DIR}>)
target_include_directories(valo_scene PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_definitions(valo_scene PRIVATE VALO_DEFAULT_DATA_PATH="${VALO_DEFAULT_DATA_PATH}")
# GLM's functions always inlined (GLM_FORCE_INLINE): in the large specialized kernels GCC's inlining
# limits otherwise leave glm's vector operators as calls (a fifth of the reference's frame time).
# Public, so that every translation unit that sees valo's types sees the same GLM.
target_compile_definitions(valo_scene PUBLIC GLM_FORCE_INLINE)
target_link_libraries(valo_scene
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE valo::options fmt::fmt assimp::assimp OpenEXR::OpenEXRCore ZLIB::ZLIB TBB::tbb)
# scene/lanes.hpp, for whoever includes it: OpenMP's simd directives only (no OpenMP runtime).
target_compile_options(valo_scene PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd>)
