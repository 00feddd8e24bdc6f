# stride_solvers: the dense QP solver (qp/); the NLP solvers of issue 4 follow.
add_library(stride_solvers STATIC qp/dense_qp.cpp qp/dense_qp_factorization.cpp qp/dense_qp_checks.cpp qp/kkt.cpp qp/soft_constraints.cpp)
target_include_directories(stride_solvers PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_solvers PUBLIC Eigen3::Eigen stride_platform)

# qp/qp_file.*: the JSON exchange format of dense QPs.
find_package(nlohmann_json 3.11 REQUIRED)
target_sources(stride_solvers PRIVATE qp/qp_file.cpp)
target_link_libraries(stride_solvers PRIVATE nlohmann_json::nlohmann_json)

# ipopt/: the full-Ipopt NLP backend (IpoptSolver) and QpNlp. Debian's Ipopt 3.11 has no CMake
# config, only ipopt.pc (which adds -DHAVE_CSTDDEF -I/usr/include/coin); linked PRIVATE, so
# that only ipopt/ipopt_solver.cpp sees Ipopt's headers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_sources(stride_solvers PRIVATE nlp_data.cpp ipopt/ipopt_solver.cpp ipopt/qp_nlp.cpp)
target_link_libraries(stride_solvers PRIVATE PkgConfig::IPOPT)
# ipopt/ipopt_options_file.*: Ipopt options from YAML (Debian's libyaml-cpp-dev).
find_package(yaml-cpp REQUIRED)
target_sources(stride_solvers PRIVATE ipopt/ipopt_options_file.cpp)
target_link_libraries(stride_solvers PRIVATE yaml-cpp)

# condensing/, sqp/: the condensed QP of the multiple-shooting OCP, SQP and real-time iteration.
add_library(stride_sqp STATIC condensing/condenser.cpp sqp/sqp_step.cpp sqp/sqp_solver.cpp
  sqp/real_time_iteration.cpp mpc_controller.cpp)
target_link_libraries(stride_sqp PUBLIC stride_solvers stride_transcription)

# nlopt/: the NLopt NLP backend (NloptSolver: SLSQP, MMA, CCSAQ). Debian's libnlopt-cxx-dev has
# two CMake packages; only the one under cmake/nlopt_cxx gives NLopt::nlopt_cxx.
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "found ${NLopt_DIR}, not nlopt_cxx: delete NLopt_DIR from the cache")
endif()
target_sources(stride_solvers PRIVATE nlopt/nlopt_solver.cpp)
target_link_libraries(stride_solvers PRIVATE NLopt::nlopt_cxx)
