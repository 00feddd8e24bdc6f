# A project of a stride user, built against an installed stride (tests/consumer.sh): this is all
# the CMake it needs.
cmake_minimum_required(VERSION 3.25)
project(stride_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(stride 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_include_directories(consumer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(consumer PRIVATE stride::stride)
