# A project that uses valo as an installed package (docs/library.md): the facade and the
# GoogleTest matchers, from find_package alone. CI builds it against a temporary install prefix:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=PREFIX -DVALO_SCENE=data/scenes/thesis-sphere.json
cmake_minimum_required(VERSION 3.25)
project(valo_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(valo 0.2 CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
set(VALO_SCENE "" CACHE FILEPATH "The scene file the test renders")

enable_testing()
include(GoogleTest)
add_executable(consumer_test consumer_test.cpp)
target_link_libraries(consumer_test PRIVATE valo::valo valo::testing GTest::gtest_main)
target_compile_definitions(consumer_test PRIVATE VALO_SCENE="${VALO_SCENE}")
gtest_discover_tests(consumer_test)
