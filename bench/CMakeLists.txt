# Benchmarks: Google Benchmark programs, run by hand (never timed assertions in tests).
add_executable(valo_reference_bench reference_bench.cpp)
target_include_directories(valo_reference_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_reference_bench PRIVATE valo::reference valo::scene valo::options benchmark::benchmark)

add_executable(valo_raster_bench raster_bench.cpp)
target_include_directories(valo_raster_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_raster_bench PRIVATE valo::realtime valo::scene valo::options benchmark::benchmark)
if(VALO_GL)
  target_link_libraries(valo_raster_bench PRIVATE valo::realtime_gl)
endif()
if(VALO_VULKAN)
  target_link_libraries(valo_raster_bench PRIVATE valo::realtime_vulkan)
endif()

add_executable(valo_compare_bench compare_bench.cpp)
target_include_directories(valo_compare_bench PRIVATE ${PROJECT_SOURCE_DIR})
# OpenImageIO directly: its EXR reader is the baseline for valo's.
target_link_libraries(valo_compare_bench PRIVATE valo::compare valo::reference valo::realtime valo::scene valo::options
                                                 benchmark::benchmark OpenImageIO::OpenImageIO)
