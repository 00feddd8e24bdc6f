# stride_bench: the benchmark suites of `stride bench` (issue 18) — cells of problem × solver ×
# integrator × variant over every layer below (cell.hpp, *_suite.cpp), their running and
# selection (runner.hpp), results.json / results.md (results.hpp) and the comparison of two
# runs (compare.hpp).
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stride_bench STATIC ${bench_sources})
target_include_directories(stride_bench PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_bench PUBLIC stride_platform stride_catalogue stride_generated stride_standard_problems
  stride_solvers stride_sqp stride_walking stride_walking3d nlohmann_json::nlohmann_json)
