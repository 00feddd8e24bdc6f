#pragma once
// A standard problem (catalogue/standard_problems.hpp) built once for the cells that share it —
// the functions traced and JIT-compiled on first use, the time recorded apart.
#include <memory>
#include <string>

#include <stride/catalogue/standard_problems.hpp>

namespace stride::bench {

struct Cell;

/// NMF of a shipped chain problem "hanging_chain_<NMF>" (1–8), else 0 (a registered problem of
/// any name included).
int shipped_chain_masses(const std::string& problem);

class SharedProblem {
 public:
  SharedProblem(std::string name, std::string integrator) : name_(std::move(name)), integrator_(std::move(integrator)) {}

  /// The problem, built on the first call; its setup and compile times go to every `cell` that
  /// asks (the problem's, whichever cell built it).
  catalogue::StandardProblem& get(Cell& cell);

 private:
  std::string name_, integrator_;
  std::unique_ptr<catalogue::StandardProblem> problem_;
  double setup_ms_ = 0.0, compile_ms_ = 0.0;
};

}  // namespace stride::bench
