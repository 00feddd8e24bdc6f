#pragma once
// The two OCPs every NMPC framework benchmarks on, defined as their reference implementations
// define them, so that stride can be timed side by side with other frameworks:
//
//   cart_pole          swing-up: N = 20 over 1 s, |F| ≤ 80 N, x0 = (0, π, 0, 0),
//                      Q = 2·diag(1e3, 1e3, 1e-2, 1e-2), R = 2e-2 (models/cart_pole.hpp), RK4.
//   hanging_chain_<n>  acados' chain of masses, NMF = n = 1..8 (models/hanging_chain.hpp):
//                      N = 15, Ts = 0.25 s, RK4 with 2 steps per interval, |u_j| ≤ 10, the wall
//                      y ≥ −0.01 at stages 1..N−1, x0 = x_init, x_ref and the initial guess
//                      (u = 0, x_k = x_ref) from data/chain_acados.json.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <stride/codegen/evaluator.hpp>
#include <stride/integrators/integrator.hpp>
#include <stride/transcription/multiple_shooting.hpp>

namespace stride::catalogue {

struct StandardProblemOptions {
  std::string integrator = "erk";  // "erk" (the problem's RK4) or "cvodes"
  codegen::Backend backend = codegen::Backend::Jit;
  std::string data_dir;            // where chain_acados.json is; empty: $STRIDE_DATA_DIR or stride's data/ (platform/resources.hpp)
};

struct StandardProblem {
  std::string name, description;
  std::unique_ptr<transcription::MultipleShooting> nlp;
  double sample_time = 0.0;
  Eigen::VectorXd x_ref;  // the chain's rest position (empty for the cart-pole)
  /// The closed-loop plant: the same ODE, integrated more finely (RK4 with 10 steps per
  /// interval), as the chain benchmark's simulation.
  std::unique_ptr<integrators::Integrator> plant;
};

struct StandardProblemInfo {
  std::string name, description;
};
/// The shipped problems followed by the registered ones.
std::vector<StandardProblemInfo> standard_problems();

/// Builds a problem; `name` and `description` of the result are filled in from its info.
using ProblemFactory = std::function<StandardProblem(const StandardProblemOptions&)>;
/// Adds a program's own problem, so that `stride solve` (apps/tool.hpp) and the benchmarks know
/// it. Throws std::invalid_argument if the name is empty or already taken, or `make` is empty.
void register_problem(StandardProblemInfo info, ProblemFactory make);

/// Throws std::invalid_argument naming the known problems for an unknown name, and
/// std::runtime_error naming the file for a missing or malformed data file.
StandardProblem make_standard_problem(std::string_view name, const StandardProblemOptions& options = {});

/// x_init and x_ref of the chain with `masses` free points, from chain_acados.json [6·masses].
struct ChainData {
  Eigen::VectorXd x_init, x_ref;
};
ChainData chain_data(int masses, const std::string& data_dir = {});

}  // namespace stride::catalogue
