# libFuzzer targets (docs/testing.md, "Fuzzing"), built by the fuzz preset with clang and
# AddressSanitizer + UBSan: cmake --preset fuzz && cmake --build --preset fuzz && scripts/fuzz.sh 60
# Each links only what its input reaches: scene/ for scene files and meshes, the compare/ files
# that parse and evaluate gates (over typed metrics) and load images, and all of compare/ for the
# pairs of compare_fuzz.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VALO_FUZZ needs clang (libFuzzer): use the fuzz preset (Debian: clang-14 libclang-rt-14-dev)")
endif()
add_library(valo_compare_inputs STATIC ${PROJECT_SOURCE_DIR}/compare/gate.cpp ${PROJECT_SOURCE_DIR}/compare/image_pair.cpp
                                       ${PROJECT_SOURCE_DIR}/compare/metrics.cpp)
target_include_directories(valo_compare_inputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(valo_compare_inputs PUBLIC valo::scene nlohmann_json::nlohmann_json PRIVATE TBB::tbb fmt::fmt)

add_custom_target(valo_fuzz)
foreach(target scene_file mesh_import gate image_load compare)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_include_directories(${target}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  # The metrics themselves: the compare target reaches all of compare/.
  target_link_libraries(${target}_fuzz PRIVATE valo::scene $<IF:$<STREQUAL:${target},compare>,valo::compare,valo_compare_inputs>)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  add_dependencies(valo_fuzz ${target}_fuzz)
endforeach()
