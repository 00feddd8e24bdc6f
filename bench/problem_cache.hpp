#pragma once
// A standard problem (catalogue/standard_problems.hpp) built once for the cells that share it —
// the functions traced and JIT-compiled on first use, the time recorded apart.
#include <memory>
#include <string>

#include <stride/catalogue/standard_problems.hpp>

namespace stride::bench {

class SharedProblem {
 public:
  SharedProblem(std::string name, std::string integrator) : name_(std::move(name)), integrator_(std::move(integrator)) {}

  /// The problem, built on the first call; its setup and compile times then go to `cell`.
  catalogue::StandardProblem& get(struct Cell& cell);

 private:
  std::string name_, integrator_;
  std::unique_ptr<catalogue::StandardProblem> problem_;
  double setup_ms_ = 0.0, compile_ms_ = 0.0;
};

}  // namespace stride::bench
