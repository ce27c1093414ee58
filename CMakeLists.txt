cmake_minimum_required(VERSION 3.25)
project(valo VERSION 0.2.0 DESCRIPTION "Reference-vs-realtime lighting validation" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A project that adds valo with add_subdirectory or FetchContent gets the libraries only, unless it
# asks for more. The app needs npm's Chart.js (app/web); the libraries do not.
option(VALO_BUILD_APP "Build the valo command line, its suites and studies" ${PROJECT_IS_TOP_LEVEL})
option(VALO_BUILD_TESTS "Build the GoogleTest suites (needs VALO_BUILD_APP)" ${PROJECT_IS_TOP_LEVEL})
option(VALO_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
if(VALO_BUILD_TESTS AND NOT VALO_BUILD_APP)
  message(FATAL_ERROR "VALO_BUILD_TESTS needs VALO_BUILD_APP: the tests run the valo command line")
endif()
option(VALO_FUZZ "Build the libFuzzer targets (tests/fuzz; clang only: the fuzz preset)" OFF)

# Where valo looks for meshes that scene files name by relative path, after the scene's own folder
# and --data-path / VALO_DATA_PATH. The public test meshes live beside the checkout (../shared/meshes).
set(VALO_DEFAULT_DATA_PATH "${PROJECT_SOURCE_DIR}/data/meshes:${PROJECT_SOURCE_DIR}/../shared/meshes"
    CACHE STRING "Built-in mesh search path (colon-separated)")

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
include(cmake/OpenImageIOIncludes.cmake)
find_package(OpenEXR CONFIG REQUIRED)
find_package(embree 3.13 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)  # FindZLIB: Debian's zlib ships no CMake config
# The OpenGL backend is built when libepoxy is there (it ships pkg-config only, no CMake config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
option(VALO_GL "Build the OpenGL/EGL backend (realtime/gl/)" ${EPOXY_FOUND})
# The Vulkan backend needs Vulkan-Hpp's headers (libvulkan-dev) and glslang (glslang-dev, with
# spirv-tools); the loader itself is opened at run time.
find_path(VULKAN_RAII_INCLUDE vulkan/vulkan_raii.hpp)
find_package(glslang CONFIG QUIET)
if(VULKAN_RAII_INCLUDE AND glslang_FOUND)
  set(_valo_vulkan_found ON)
else()
  set(_valo_vulkan_found OFF)
endif()
option(VALO_VULKAN "Build the Vulkan backend (realtime/vulkan/)" ${_valo_vulkan_found})

include(GNUInstallDirs)
# Where OpenImageIO's module is installed (scene/oiio_module.hpp), relative to the prefix.
set(VALO_OIIO_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/valo)
include(cmake/CompileOptions.cmake)
include(cmake/LoaderOrder.cmake)

add_subdirectory(scene)
add_subdirectory(reference)
add_subdirectory(realtime)
add_subdirectory(compare)
if(VALO_GL)
  if(NOT EPOXY_FOUND)
    message(FATAL_ERROR "VALO_GL needs libepoxy (Debian: libepoxy-dev)")
  endif()
  add_subdirectory(realtime/gl)
endif()
if(VALO_VULKAN)
  if(NOT _valo_vulkan_found)
    message(FATAL_ERROR "VALO_VULKAN needs libvulkan-dev, glslang-dev and spirv-tools")
  endif()
  add_subdirectory(realtime/vulkan)
else()
  message(STATUS "valo: the Vulkan backend is off (install libvulkan-dev, glslang-dev and spirv-tools to build it)")
endif()
add_subdirectory(app)
add_subdirectory(library)
include(cmake/Install.cmake)

if(VALO_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

if(VALO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(VALO_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(examples/minimal-renderer)  # the external renderer the example suite gates
  add_subdirectory(tests)
endif()
