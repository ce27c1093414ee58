# The suite runner and its outputs (docs/suite.md): suite files, the reference cache, results.json,
# junit.xml, summary.md and the HTML report.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)

# The report's page, styles and script, and Chart.js from npm (package.json; installed by
# scripts/install-deps.sh), embedded so a report needs nothing beside valo.
set(_chartjs ${PROJECT_SOURCE_DIR}/node_modules/chart.js/dist/chart.umd.js)
if(NOT EXISTS ${_chartjs})
  message(FATAL_ERROR "${_chartjs} is missing: run scripts/install-deps.sh (it runs npm ci for the report's Chart.js)")
endif()
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
valo_embed_text(${_generated}/suite_report_assets.hpp valo::suite::html
  ${CMAKE_CURRENT_SOURCE_DIR}/report/report.html ${CMAKE_CURRENT_SOURCE_DIR}/report/report.css
  ${CMAKE_CURRENT_SOURCE_DIR}/report/report.js ${_chartjs})

# Digests of the sources, rewritten at every build when they change (cmake/CodeHash.cmake).
add_custom_target(valo_code_version
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUTPUT=${_generated}/app/suite/code_version.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/CodeHash.cmake
  BYPRODUCTS ${_generated}/app/suite/code_version.hpp
  COMMENT "Digest of valo's sources")

add_library(valo_suite
  baseline.cpp
  content_hash.cpp
  html_report.cpp
  junit.cpp
  merge.cpp
  results.cpp
  run_suite.cpp
  suite_file.cpp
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
  PRIVATE valo::options PkgConfig::XXHASH pugixml::pugixml fmt::fmt)
if(VALO_GL)
  target_link_libraries(valo_suite PRIVATE valo::realtime_gl)
endif()
