# A parent project that takes stride in with add_subdirectory (tests/subproject.sh): stride must
# leave the parent's build type alone, register no tests, and offer stride::stride.
cmake_minimum_required(VERSION 3.25)
project(stride_parent LANGUAGES C CXX)
add_subdirectory(${STRIDE_SOURCE} stride)
if(CMAKE_BUILD_TYPE)
  message(FATAL_ERROR "stride set the parent's CMAKE_BUILD_TYPE to '${CMAKE_BUILD_TYPE}'")
endif()
if(NOT TARGET stride::stride OR NOT TARGET stride::solvers)
  message(FATAL_ERROR "stride::stride and stride::solvers are missing")
endif()
enable_testing()
