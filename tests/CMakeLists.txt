include(GoogleTest)
# Every test runs the Vulkan backend under VK_LAYER_KHRONOS_validation, and any message it gives
# fails the test (realtime/vulkan/vulkan_context.hpp).
function(valo_discover_tests target)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "VALO_VULKAN_VALIDATION=1")
endfunction()

# One GoogleTest binary per module (CONTRIBUTING.md, "Code style" 12). Tests find data/ and the public meshes beside
# the checkout through these definitions.
set(VALO_TEST_DEFINITIONS
  VALO_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  VALO_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")

add_executable(valo_scene_tests
  scene/atomic_file_test.cpp
  scene/camera_test.cpp
  scene/data_path_test.cpp
  scene/exr_reader_test.cpp
  scene/image_draw_test.cpp
  scene/image_io_test.cpp
  scene/isa_test.cpp
  scene/json_reader_test.cpp
  scene/lanes_test.cpp
  scene/lighting_lanes_test.cpp
  scene/lighting_test.cpp
  scene/mesh_import_test.cpp
  scene/mesh_topology_test.cpp
  scene/scene_file_test.cpp
  scene/tessellation_test.cpp
  scene/vertex_normals_test.cpp)
target_compile_definitions(valo_scene_tests PRIVATE ${VALO_TEST_DEFINITIONS})
# OpenImageIO directly: the EXR reader is tested against its reader.
target_include_directories(valo_scene_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_scene_tests PRIVATE valo::scene valo::options GTest::gtest_main fmt::fmt ZLIB::ZLIB
                                               OpenImageIO::OpenImageIO)
valo_discover_tests(valo_scene_tests)

add_executable(valo_app_tests app/cli_test.cpp app/bad_input_test.cpp app/bench_test.cpp app/cache_test.cpp app/distributed_examples_test.cpp app/external_renderer_test.cpp app/shard_environment_test.cpp app/figures_test.cpp app/stress_test.cpp app/stress_numbers_test.cpp
  app/baseline_store_test.cpp app/ci_output_test.cpp app/expectation_test.cpp app/gating_test.cpp app/mismatch_test.cpp
  app/diff_viewer_test.cpp app/retries_test.cpp app/report_test.cpp app/suite_test.cpp app/timing_verdict_test.cpp app/highlight_shape_test.cpp
  app/outline_deviation_test.cpp app/slope_change_test.cpp app/claim_scenes_test.cpp app/operation_count_test.cpp)
target_compile_definitions(valo_app_tests PRIVATE ${VALO_TEST_DEFINITIONS} VALO_EXECUTABLE="$<TARGET_FILE:valo>"
                           VALO_MINIMAL_RENDERER="$<TARGET_FILE:minimal-renderer>"
                           VALO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(valo_app_tests PRIVATE valo::options GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json
                                             OpenImageIO::OpenImageIO valo::studies valo::reference valo::realtime valo::suite)
target_include_directories(valo_app_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(valo_app_tests valo minimal-renderer)
valo_discover_tests(valo_app_tests)

add_executable(valo_reference_tests
  reference/analytic_intersect_test.cpp
  reference/coverage_ambiguity_test.cpp
  reference/triangle_intersect_test.cpp
  reference/reference_test.cpp
  reference/visibility_oracle_test.cpp)
target_compile_definitions(valo_reference_tests PRIVATE ${VALO_TEST_DEFINITIONS})
target_include_directories(valo_reference_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_reference_tests PRIVATE valo::reference valo::scene valo::options GTest::gtest_main fmt::fmt)
valo_discover_tests(valo_reference_tests)

add_executable(valo_realtime_tests realtime/clipper_test.cpp realtime/dcheck_test.cpp realtime/rasterizer_test.cpp realtime/determinism_test.cpp realtime/render_space_test.cpp
                                  realtime/visibility_test.cpp)
target_include_directories(valo_realtime_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(valo_realtime_tests PRIVATE ${VALO_TEST_DEFINITIONS})
target_link_libraries(valo_realtime_tests PRIVATE valo::realtime valo::reference valo::scene valo::options GTest::gtest_main fmt::fmt)
valo_discover_tests(valo_realtime_tests)

if(VALO_GL)
  # Runs on Mesa's llvmpipe where there is no GPU (the dependency script installs it).
  add_executable(valo_gl_tests realtime/gl_test.cpp)
  target_compile_definitions(valo_gl_tests PRIVATE ${VALO_TEST_DEFINITIONS})
  target_include_directories(valo_gl_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(valo_gl_tests PRIVATE valo::realtime_gl valo::reference valo::scene valo::options GTest::gtest_main fmt::fmt)
  valo_discover_tests(valo_gl_tests)
  target_compile_definitions(valo_app_tests PRIVATE VALO_HAS_GL=1)
endif()

if(VALO_VULKAN)
  # Runs on Mesa's lavapipe where there is no GPU (the dependency script installs it).
  add_executable(valo_vulkan_tests realtime/vulkan_test.cpp)
  target_compile_definitions(valo_vulkan_tests PRIVATE ${VALO_TEST_DEFINITIONS})
  target_include_directories(valo_vulkan_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_include_directories(valo_vulkan_tests SYSTEM PRIVATE ${VULKAN_RAII_INCLUDE})
  target_link_libraries(valo_vulkan_tests PRIVATE valo::realtime_vulkan valo::reference valo::scene valo::options
                                                  GTest::gtest_main fmt::fmt)
  if(VALO_GL)
    target_link_libraries(valo_vulkan_tests PRIVATE valo::realtime_gl)
  endif()
  valo_discover_tests(valo_vulkan_tests)
  target_compile_definitions(valo_app_tests PRIVATE VALO_HAS_VULKAN=1)
endif()

# compare/ against OpenImageIO's compare, sort-based percentiles, a direct SSIM and the FLIP
# reference values in ../shared/flip.
add_executable(valo_compare_tests
  compare/error_stats_test.cpp
  compare/flip_math_test.cpp
  compare/flip_test.cpp
  compare/gate_test.cpp
  compare/heatmap_test.cpp
  compare/metrics_test.cpp
  compare/ssim_test.cpp
  compare/stochastic_test.cpp
  compare/tolerance_test.cpp)
target_compile_definitions(valo_compare_tests PRIVATE ${VALO_TEST_DEFINITIONS} VALO_SHARED_FLIP="${PROJECT_SOURCE_DIR}/../shared/flip")
target_link_libraries(valo_compare_tests PRIVATE valo::compare valo::scene valo::options OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json GTest::gtest_main fmt::fmt)
valo_discover_tests(valo_compare_tests)

# The library facade and the GoogleTest matchers (library/).
add_executable(valo_library_tests library/testing_test.cpp library/isa_identity_test.cpp)
target_compile_definitions(valo_library_tests PRIVATE ${VALO_TEST_DEFINITIONS})
target_include_directories(valo_library_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_library_tests PRIVATE valo::testing valo::options GTest::gtest_main fmt::fmt)
valo_discover_tests(valo_library_tests)

# valo export: the glTF read back by hand and through valo's importer (tests/export).
add_executable(valo_export_tests export/scene_export_test.cpp)
target_compile_definitions(valo_export_tests PRIVATE ${VALO_TEST_DEFINITIONS})
target_include_directories(valo_export_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_export_tests PRIVATE valo::export valo::reference valo::scene valo::options GTest::gtest_main fmt::fmt)
valo_discover_tests(valo_export_tests)
