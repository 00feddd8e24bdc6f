# A stride user's project (examples/README.md): a planar quadrotor model, solved, flown in
# closed loop, and generated as C — built against an installed stride with nothing but
# CMAKE_PREFIX_PATH, or inside stride's tree (STRIDE_BUILD_EXAMPLES).
cmake_minimum_required(VERSION 3.25)
project(stride_quadrotor LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
if(NOT TARGET stride::stride)
  find_package(stride 0.1 REQUIRED)
endif()

add_executable(quadrotor main.cpp)
target_link_libraries(quadrotor PRIVATE stride::stride)
target_compile_definitions(quadrotor PRIVATE QUADROTOR_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot.py")
# The model's C, generated and compiled at build time: quadrotor.h, stride_quadrotor_*.
stride_add_model_codegen(TARGET quadrotor HEADER quadrotor.hpp MODEL example::Quadrotor NAME quadrotor)

# The stride tool with the quadrotor registered (tool_main.cpp).
add_executable(quadrotor_tool tool_main.cpp)
target_link_libraries(quadrotor_tool PRIVATE stride::tool)
