# The stride command-line tool, at build/stride.
find_package(nlohmann_json 3.11 REQUIRED)
add_executable(stride stride.cpp qp_command.cpp solve_command.cpp run_command.cpp progress.cpp)
target_link_libraries(stride PRIVATE stride_platform stride_models stride_solvers stride_sqp stride_standard_problems stride_walking stride_walking3d
  CLI11::CLI11 nlohmann_json::nlohmann_json)
