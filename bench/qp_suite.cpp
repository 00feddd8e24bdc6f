// The QP suite: stride's dense QP solvers on chapter 2's walking QPs along a receding-horizon run
// (walking_qp_sequence.hpp), each QP solved
//   cold — a new solver constructed (its workspace allocated) and solving without a start;
//   warm — one solver along the sequence, from the previous solution's working set shifted by a
//          sample (§2.5.2), the shift done outside the timed region;
// by DenseQpSolver (dense_qp) and SoftConstraintQpSolver with every row soft and ρ = 1e4, above
// all multipliers, so that its solutions are the hard ones (soft_qp). Per cell: the mean
// iterations, and the largest relative KKT residuals over the sequence, each computed
// independently of the solver (solvers/qp/kkt.hpp) outside the timed region.
#include <algorithm>
#include <optional>
#include <string>
#include <type_traits>

#include <stride/bench/cell.hpp>
#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/bench/walking_qp_sequence.hpp>
#include <stride/solvers/qp/kkt.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>

namespace stride::bench {

namespace {

using solvers::qp::QpProblem;

constexpr double kSoftPenalty = 1e4;

struct Worst {
  double stationarity = 0, primal = 0, complementarity = 0, iterations = 0;
  int failed = 0;
  std::string first_failure;
  void add(const QpProblem& qp, solvers::qp::QpStatus status, const std::string& message, const Eigen::VectorXd& x,
           const Eigen::VectorXd& y_bounds, const Eigen::VectorXd& y_constraints, int qp_iterations, int index) {
    iterations += qp_iterations;
    if (status != solvers::qp::QpStatus::Solved) {
      if (failed++ == 0)
        first_failure = "QP " + std::to_string(index) + ": " + solvers::qp::to_string(status) + ": " + message;
      return;
    }
    const solvers::qp::KktResiduals k = solvers::qp::kkt_residuals(qp, x, y_bounds, y_constraints);
    stationarity = std::max(stationarity, k.stationarity_relative);
    primal = std::max(primal, k.primal_relative);
    complementarity = std::max(complementarity, std::max(k.complementarity_relative, k.dual_sign_relative));
  }
  void finish(Cell& cell, int solves) const {
    cell.iterations = iterations / solves;
    cell.stationarity = stationarity;
    cell.primal_infeasibility = primal;
    cell.complementarity = complementarity;
    cell.status = failed == 0 ? "solved" : "failed";
    if (failed) cell.message = std::to_string(failed) + " of " + std::to_string(solves) + " QPs failed; " + first_failure;
  }
};

solvers::qp::SoftConstraintSettings soft_settings() {
  solvers::qp::SoftConstraintSettings s;
  s.penalty = kSoftPenalty;
  return s;
}

void shift(const solvers::qp::WorkingSet& previous, int N, solvers::qp::WorkingSet& start) {
  shift_by_one_sample(previous.bounds, N, start.bounds);
  shift_by_one_sample(previous.constraints, N, start.constraints);
}
void shift(const solvers::qp::SoftWorkingSet& previous, int N, solvers::qp::SoftWorkingSet& start) {
  shift(previous.active, N, start.active);
  shift_by_one_sample(previous.softened, N, start.softened);
}

// Times every QP of the sequence but the first (whose warm start would be empty), `repeats` times.
template <bool soft>
void measure(Cell& cell, int N, int samples, int repeats, bool warm) {
  using Solver = std::conditional_t<soft, solvers::qp::SoftConstraintQpSolver, solvers::qp::DenseQpSolver>;
  using Start = std::conditional_t<soft, solvers::qp::SoftWorkingSet, solvers::qp::WorkingSet>;
  using Settings = std::conditional_t<soft, solvers::qp::SoftConstraintSettings, solvers::qp::QpSettings>;
  Settings settings{};
  if constexpr (soft) settings = soft_settings();
  const std::vector<QpProblem> qps = walking_qp_sequence(N, samples);
  const int n = 2 * N, m = 4 * N + 8;
  Sampler sampler(repeats * samples);
  Worst worst;
  Solver sequence_solver(n, m, settings);
  std::optional<Solver> fresh;
  Start start;
  for (int r = 0; r < repeats; ++r)
    for (int i = 0; i < samples; ++i) {
      const QpProblem& qp = qps[static_cast<std::size_t>(i)];
      const Start* from = warm && i > 0 ? &start : nullptr;
      fresh.reset();  // a cold solve's predecessor is freed outside the timed region
      if (i > 0) sampler.begin();
      Solver& solver = warm ? sequence_solver : fresh.emplace(n, m, settings);
      const auto& result = solver.solve(qp, from);
      if (i > 0) sampler.end();
      if (i > 0 && r == 0)
        worst.add(qp, result.status, result.message, result.x, result.y_bounds, result.y_constraints, result.iterations, i);
      if (warm) shift(result.working_set, N, start);
    }
  sampler.finish(cell);
  worst.finish(cell, samples - 1);
  cell.repeats = repeats;
}

}  // namespace

std::vector<CellPlan> plan_qp_suite(const SuiteOptions& options) {
  const int samples = options.quick ? 40 : 120, repeats = options.repeats(5, 1);
  std::vector<CellPlan> plans;
  for (const int N : {18, 32})
    for (const bool soft : {false, true})
      for (const bool warm : {false, true}) {
        Cell c;
        c.suite = "qp";
        c.problem = "walking_qp_" + std::to_string(2 * N) + "x" + std::to_string(4 * N + 8);
        c.solver = soft ? "soft_qp" : "dense_qp";
        c.variant = warm ? "warm" : "cold";
        c.size = {{"n", 2 * N}, {"m", 4 * N + 8}, {"N", N}, {"qps", samples - 1}};
        c.baseline = "qp/walking_qp_36x80/dense_qp/-/cold";
        plans.push_back({c, [=](Cell& cell) {
                            if (soft) measure<true>(cell, N, samples, repeats, warm);
                            else measure<false>(cell, N, samples, repeats, warm);
                          }});
      }
  return plans;
}

}  // namespace stride::bench
