# A walking scenario of the user's own, run from C++ (examples/README.md): built against an
# installed stride with nothing but CMAKE_PREFIX_PATH, or inside stride's tree
# (STRIDE_BUILD_EXAMPLES).
cmake_minimum_required(VERSION 3.25)
project(stride_custom_scenario LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
if(NOT TARGET stride::stride)
  find_package(stride 0.1 REQUIRED)
endif()

add_executable(custom_scenario main.cpp)
target_link_libraries(custom_scenario PRIVATE stride::walking)
target_compile_definitions(custom_scenario PRIVATE CUSTOM_SCENARIO_FILE="${CMAKE_CURRENT_SOURCE_DIR}/my_walk.yaml")
