# stride_tool: the command-line tool as a library (apps/tool.hpp), for programs that register
# their own models and problems; the stride tool itself, at build/stride, is its main.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(MPI REQUIRED COMPONENTS C)  # `stride sweep` under mpirun (Debian's OpenMPI)
add_library(stride_tool STATIC tool.cpp qp_command.cpp solve_command.cpp run_command.cpp biped_command.cpp sweep_command.cpp tune_command.cpp bench_command.cpp
  mpi_ranks.cpp plot_script.cpp progress.cpp)
target_include_directories(stride_tool PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_tool PUBLIC stride_platform stride_catalogue stride_solvers stride_sqp stride_standard_problems
  stride_walking stride_walking3d stride_bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json MPI::MPI_C)
# The tool counts heap allocations for `stride bench` (allocation_counter.cpp, the main program only).
add_executable(stride stride.cpp allocation_counter.cpp)
target_link_libraries(stride PRIVATE stride_tool)
