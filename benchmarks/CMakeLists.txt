find_package(benchmark REQUIRED)

# The codegen and integrators suites of `stride bench` (bench/) time what bench_codegen and
# bench_integrators did; the binaries here time one component each.

# bench_qp: the dense QP on receding-horizon walking QPs, cold vs warm.
add_executable(bench_qp bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE stride_bench benchmark::benchmark)
set_target_properties(bench_qp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
add_test(NAME benchmarks.qp_smoke COMMAND bench_qp --benchmark_min_time=0.001 --benchmark_repetitions=1)

# bench_rti: real-time iteration per closed-loop sample, preparation and feedback phases.
add_executable(bench_rti bench_rti.cpp)
target_link_libraries(bench_rti PRIVATE stride_sqp stride_standard_problems benchmark::benchmark)
set_target_properties(bench_rti PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
add_test(NAME benchmarks.rti_smoke COMMAND bench_rti --benchmark_min_time=0.001 --benchmark_repetitions=1
  --benchmark_filter=hanging_chain/1|point_mass)
set_tests_properties(benchmarks.rti_smoke PROPERTIES
  ENVIRONMENT "STRIDE_JIT_CACHE=${PROJECT_BINARY_DIR}/jit-cache;STRIDE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")

# bench_condensing: the condenser alone on the hanging chain's QPs (issue 19's condensing target).
add_executable(bench_condensing bench_condensing.cpp)
target_link_libraries(bench_condensing PRIVATE stride_sqp stride_standard_problems benchmark::benchmark)
set_target_properties(bench_condensing PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
add_test(NAME benchmarks.condensing_smoke COMMAND bench_condensing --benchmark_min_time=0.001 --benchmark_repetitions=1
  --benchmark_filter=chain/1$)
set_tests_properties(benchmarks.condensing_smoke PROPERTIES
  ENVIRONMENT "STRIDE_JIT_CACHE=${PROJECT_BINARY_DIR}/jit-cache;STRIDE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")

# bench_walking: the herdt2010 walking scenario in closed loop, warm vs cold QPs.
add_executable(bench_walking bench_walking.cpp)
target_link_libraries(bench_walking PRIVATE stride_walking benchmark::benchmark)
target_compile_definitions(bench_walking PRIVATE STRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_walking PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
add_test(NAME benchmarks.walking_smoke COMMAND bench_walking --benchmark_min_time=0.001 --benchmark_repetitions=1)

# bench_stairs: time per MPC sample of the stair climb (§4.3) per solver (Ipopt, 2 SQP
# iterations, RTI) and integrator (erk, cvodes).
add_executable(bench_stairs bench_stairs.cpp)
target_link_libraries(bench_stairs PRIVATE stride_walking3d benchmark::benchmark)
target_compile_definitions(bench_stairs PRIVATE STRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_stairs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
add_test(NAME benchmarks.stairs_smoke COMMAND bench_stairs --benchmark_repetitions=1 --benchmark_filter=integrator:0)
set_tests_properties(benchmarks.stairs_smoke PROPERTIES
  ENVIRONMENT "STRIDE_JIT_CACHE=${PROJECT_BINARY_DIR}/jit-cache")
