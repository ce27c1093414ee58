# The suite runner and its outputs (docs/suite.md): suite files, the reference cache, results.json,
# junit.xml, summary.md and the HTML report (its page: app/web/).
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Digests of the sources, rewritten at every build when they change (cmake/CodeHash.cmake).
add_custom_target(valo_code_version
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUTPUT=${_generated}/app/suite/code_version.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/CodeHash.cmake
  BYPRODUCTS ${_generated}/app/suite/code_version.hpp
  COMMENT "Digest of valo's sources")

add_library(valo_suite
  baseline.cpp
  baseline_store.cpp
  ci_output.cpp
  content_hash.cpp
  expectation.cpp
  external_renderer.cpp
  html_report.cpp
  ignore_region.cpp
  junit.cpp
  merge.cpp
  mismatch.cpp
  process.cpp
  reference_cache.cpp
  results.cpp
  run_suite.cpp
  shard_environment.cpp
  suite_file.cpp
  suite_results.cpp
  summary_markdown.cpp)
add_library(valo::suite ALIAS valo_suite)
add_dependencies(valo_suite valo_code_version)
target_include_directories(valo_suite PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> PRIVATE ${_generated})
target_compile_definitions(valo_suite PRIVATE VALO_VERSION="${PROJECT_VERSION}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(pugixml CONFIG REQUIRED)
target_link_libraries(valo_suite
  PUBLIC valo::scene valo::reference valo::realtime valo::compare nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE valo::backend valo::export valo::web valo::options PkgConfig::XXHASH pugixml::pugixml fmt::fmt ZLIB::ZLIB)

