#include <stride/bench/problem_cache.hpp>

#include <stride/bench/cell.hpp>
#include <stride/platform/stopwatch.hpp>

namespace stride::bench {

int shipped_chain_masses(const std::string& problem) {
  for (int masses = 1; masses <= 8; ++masses)
    if (problem == "hanging_chain_" + std::to_string(masses)) return masses;
  return 0;
}

catalogue::StandardProblem& SharedProblem::get(Cell& cell) {
  if (!problem_) {
    const platform::Stopwatch stopwatch;
    catalogue::StandardProblemOptions options;
    options.integrator = integrator_;
    problem_ = std::make_unique<catalogue::StandardProblem>(catalogue::make_standard_problem(name_, options));
    setup_ms_ = stopwatch.elapsed_ms();
    compile_ms_ = stopwatch.compile_ms();
  }
  cell.setup_ms += setup_ms_;
  cell.compile_ms += compile_ms_;
  return *problem_;
}

}  // namespace stride::bench
