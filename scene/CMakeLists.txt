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
  scene.cpp
  scene_file.cpp
  scene_info.cpp
  shape.cpp
  tessellation.cpp
  transform.cpp
  vertex_normals.cpp
  weld.cpp)
add_library(valo::scene ALIAS valo_scene)
target_include_directories(valo_scene PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_definitions(valo_scene PRIVATE VALO_DEFAULT_DATA_PATH="${VALO_DEFAULT_DATA_PATH}")
# GLM's functions always inlined (GLM_FORCE_INLINE): in the large specialized kernels GCC's inlining
# limits otherwise leave glm's vector operators as calls (a fifth of the reference's frame time).
# Public, so that every translation unit that sees valo's types sees the same GLM.
target_compile_definitions(valo_scene PUBLIC GLM_FORCE_INLINE)
target_link_libraries(valo_scene
  PUBLIC glm::glm nlohmann_json::nlohmann_json
  PRIVATE valo::options fmt::fmt assimp::assimp OpenImageIO::OpenImageIO OpenEXR::OpenEXRCore ZLIB::ZLIB TBB::tbb)
# scene/lanes.hpp, for whoever includes it: OpenMP's simd directives only (no OpenMP runtime).
target_compile_options(valo_scene PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-fopenmp-simd>)
