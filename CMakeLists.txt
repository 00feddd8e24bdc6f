cmake_minimum_required(VERSION 3.25)
project(stride VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Nonlinear MPC for legged locomotion")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRIDE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

add_compile_options(-Wall -Wextra)
if(STRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Eigen then asserts on any heap allocation while tests forbid it (test_allocations.cpp):
  # Eigen allocates with malloc, which the tests' counting operator new does not see.
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)

# The executable lands at build/stride.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_subdirectory(platform)
add_subdirectory(codegen)
add_subdirectory(ocp)
add_subdirectory(integrators)
add_subdirectory(solvers)
add_subdirectory(models)
add_subdirectory(walking)
add_subdirectory(walking3d)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(STRIDE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
