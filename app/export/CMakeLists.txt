# valo export (docs/external-renderers.md): a scene as glTF 2.0 plus camera.json, for the
# renderers a suite runs as external backends. tinygltf is Debian's shared build (libtinygltf-dev).
find_package(TinyGLTF CONFIG REQUIRED)
add_library(valo_export scene_export.cpp)
add_library(valo::export ALIAS valo_export)
target_include_directories(valo_export PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_definitions(valo_export PRIVATE VALO_VERSION="${PROJECT_VERSION}")
target_link_libraries(valo_export PUBLIC valo::scene nlohmann_json::nlohmann_json
                                  PRIVATE valo::options TinyGLTF::TinyGLTF fmt::fmt)
