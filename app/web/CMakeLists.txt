# The HTML pages valo writes (suite report, bench page, figures sweep): their templates, styles and scripts, and
# Chart.js from npm (package.json; installed by scripts/install-deps.sh), embedded at configure
# time so a page needs nothing beside valo and opens from disk with no network.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
set(_chartjs ${PROJECT_SOURCE_DIR}/node_modules/chart.js/dist/chart.umd.js)
if(NOT EXISTS ${_chartjs})
  message(FATAL_ERROR "${_chartjs} is missing: run scripts/install-deps.sh (it runs npm ci for Chart.js)")
endif()
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
valo_embed_text(${_generated}/web_assets.hpp valo::web::assets
  ${CMAKE_CURRENT_SOURCE_DIR}/page.html ${CMAKE_CURRENT_SOURCE_DIR}/page.css ${CMAKE_CURRENT_SOURCE_DIR}/common.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report.html ${CMAKE_CURRENT_SOURCE_DIR}/report.css ${CMAKE_CURRENT_SOURCE_DIR}/diff_viewer.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report.js
  ${CMAKE_CURRENT_SOURCE_DIR}/bench.html ${CMAKE_CURRENT_SOURCE_DIR}/bench.js
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep.html ${CMAKE_CURRENT_SOURCE_DIR}/sweep.js
  ${_chartjs})

add_library(valo_web web_page.cpp)
add_library(valo::web ALIAS valo_web)
target_include_directories(valo_web PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> PRIVATE ${_generated})
target_link_libraries(valo_web PUBLIC nlohmann_json::nlohmann_json PRIVATE valo::options)
