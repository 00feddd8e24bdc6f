# The stride command-line tool, at build/stride.
add_executable(stride stride.cpp qp_command.cpp)
target_link_libraries(stride PRIVATE stride_models stride_solvers CLI11::CLI11)
