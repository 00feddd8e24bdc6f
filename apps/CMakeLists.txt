# The stride command-line tool, at build/stride.
add_executable(stride stride.cpp)
target_link_libraries(stride PRIVATE stride_models CLI11::CLI11)
