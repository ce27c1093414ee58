# minimal-renderer: the example engine valo gates in examples/suite.json (docs/external-renderers.md).
# Builds on its own (cmake -S examples/minimal-renderer) or as part of valo's tests.
cmake_minimum_required(VERSION 3.25)
project(minimal-renderer LANGUAGES CXX)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
add_executable(minimal-renderer main.cpp)
target_compile_features(minimal-renderer PRIVATE cxx_std_20)
target_link_libraries(minimal-renderer PRIVATE TinyGLTF::TinyGLTF OpenImageIO::OpenImageIO glm::glm nlohmann_json::nlohmann_json)
