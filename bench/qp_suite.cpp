// The QP suite: stride's dense QP solvers on chapter 2's walking QPs along a receding-horizon run
// (walking_qp_sequence.hpp), each QP solved
//   cold — a new solver constructed (its workspace allocated) and solving without a start;
//   warm — one solver along the sequence, from the previous solution's working set shifted by a
//          sample (§2.5.2), the shift done outside the timed region;
// by DenseQpSolver (dense_qp) and SoftConstraintQpSolver with every row soft and ρ = 1e4, above
// all multipliers, so that its solutions are the hard ones (soft_qp). Per cell: the mean
// iterations, and the largest relative KKT residuals over the sequence, each computed
// independently of the solver (solvers/qp/kkt.hpp) outside the timed region.
// QP files given with --qp (stride's format; the qpsolvers benchmarks' .npz through
// tools/npz_to_qp.py) add a cold cell each (construct + solve, repeated), and, when two or more
// share their sizes, a warm cell solving them in the order given, each from the previous one's
// working set (qp_files/dense_qp/-/warm).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <stride/bench/cell.hpp>
#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/bench/walking_qp_sequence.hpp>
#include <stride/solvers/qp/kkt.hpp>
#include <stride/solvers/qp/qp_file.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>

namespace stride::bench {

namespace {

using solvers::qp::QpProblem;

constexpr double kSoftPenalty = 1e4;

struct Worst {
  double stationarity = 0, primal = 0, complementarity = 0, iterations = 0;
  int failed = 0, solved = 0;
  std::string first_failure;
  void add(const QpProblem& qp, solvers::qp::QpStatus status, const std::string& message, const Eigen::VectorXd& x,
           const Eigen::VectorXd& y_bounds, const Eigen::VectorXd& y_constraints, int qp_iterations, int index) {
    iterations += qp_iterations;
    if (status != solvers::qp::QpStatus::Solved) {
      if (failed++ == 0)
        first_failure = "QP " + std::to_string(index) + ": " + solvers::qp::to_string(status) + ": " + message;
      return;
    }
    ++solved;
    const solvers::qp::KktResiduals k = solvers::qp::kkt_residuals(qp, x, y_bounds, y_constraints);
    stationarity = std::max(stationarity, k.stationarity_relative);
    primal = std::max(primal, k.primal_relative);
    complementarity = std::max(complementarity, std::max(k.complementarity_relative, k.dual_sign_relative));
  }
  void finish(Cell& cell, int solves) const {
    cell.iterations = iterations / solves;
    cell.stationarity = solved ? stationarity : kNotMeasured;  // of the solved QPs
    cell.primal_infeasibility = solved ? primal : kNotMeasured;
    cell.complementarity = solved ? complementarity : kNotMeasured;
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
  worst.finish(cell, samples - 1);
  sampler.finish(cell);  // after: its note on dropped samples joins the message
  cell.repeats = repeats;
}

// A QP file solved cold `repeats` times: a solver constructed and solving each time.
void measure_file_cold(Cell& cell, const QpProblem& qp, int repeats) {
  const int n = static_cast<int>(qp.g.size()), m = static_cast<int>(qp.lbA.size());
  Sampler sampler(repeats);
  Worst worst;
  std::optional<solvers::qp::DenseQpSolver> solver;
  for (int r = 0; r < repeats; ++r) {
    solver.reset();
    sampler.begin();
    const solvers::qp::QpResult& result = solver.emplace(n, m).solve(qp);
    sampler.end();
    if (r == 0) worst.add(qp, result.status, result.message, result.x, result.y_bounds, result.y_constraints, result.iterations, 0);
  }
  worst.finish(cell, 1);
  sampler.finish(cell);  // after: its note on dropped samples joins the message
  cell.repeats = repeats;
}

// The files in order, each from the previous one's working set; the first untimed.
void measure_files_warm(Cell& cell, const std::vector<QpProblem>& qps, int repeats) {
  const int n = static_cast<int>(qps[0].g.size()), m = static_cast<int>(qps[0].lbA.size());
  solvers::qp::DenseQpSolver solver(n, m);
  solvers::qp::WorkingSet start;
  Sampler sampler(repeats * static_cast<int>(qps.size()));
  Worst worst;
  for (int r = 0; r < repeats; ++r)
    for (std::size_t i = 0; i < qps.size(); ++i) {
      if (i > 0) sampler.begin();
      const solvers::qp::QpResult& result = solver.solve(qps[i], i > 0 ? &start : nullptr);
      if (i > 0) sampler.end();
      if (i > 0 && r == 0)
        worst.add(qps[i], result.status, result.message, result.x, result.y_bounds, result.y_constraints,
                  result.iterations, static_cast<int>(i));
      start = result.working_set;
    }
  worst.finish(cell, static_cast<int>(qps.size()) - 1);
  sampler.finish(cell);  // after: its note on dropped samples joins the message
  cell.repeats = repeats;
}

void add_file_cells(std::vector<CellPlan>& plans, const SuiteOptions& options) {
  auto qps = std::make_shared<std::vector<QpProblem>>();
  std::set<std::string> names;
  for (const std::string& file : options.qp_files) {
    solvers::qp::NamedQp named;
    try {
      named = solvers::qp::read_qp_file(file);
    } catch (const solvers::qp::QpFileError& e) {
      throw std::invalid_argument(std::string("--qp: ") + e.what());
    }
    std::string name = named.name.empty() ? std::filesystem::path(file).stem().string() : named.name;
    // The name becomes part of a cell id and a table row: plain characters only, none of the suite's own.
    const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
    });
    if (!plain)
      throw std::invalid_argument("--qp " + file + ": the QP's name '" + name +
                                  "' must be letters, digits, '_', '-' and '.' (it names a cell)");
    if (name == "qp_files" || name.starts_with("walking_qp_") || !names.insert(name).second)
      throw std::invalid_argument("--qp " + file + ": the name '" + name + "' is taken (another file's or the suite's)");
    Cell c;
    c.suite = "qp";
    c.problem = name;
    c.solver = "dense_qp";
    c.variant = "cold";
    c.size = {{"n", static_cast<double>(named.problem.g.size())}, {"m", static_cast<double>(named.problem.lbA.size())}};
    c.baseline = "qp/walking_qp_36x80/dense_qp/-/warm";
    const int repeats = options.repeats(20, 3);
    qps->push_back(std::move(named.problem));
    plans.push_back({c, [qps, index = qps->size() - 1, repeats](Cell& cell) {
                       measure_file_cold(cell, (*qps)[index], repeats);
                     }});
  }
  if (qps->size() < 2) return;
  for (const QpProblem& qp : *qps)
    if (qp.g.size() != qps->front().g.size() || qp.lbA.size() != qps->front().lbA.size()) return;  // no sequence
  Cell c;
  c.suite = "qp";
  c.problem = "qp_files";
  c.solver = "dense_qp";
  c.variant = "warm";
  c.size = {{"n", static_cast<double>(qps->front().g.size())}, {"m", static_cast<double>(qps->front().lbA.size())},
            {"qps", static_cast<double>(qps->size() - 1)}};
  c.baseline = "qp/walking_qp_36x80/dense_qp/-/warm";
  const int repeats = options.repeats(5, 1);
  plans.push_back({c, [qps, repeats](Cell& cell) { measure_files_warm(cell, *qps, repeats); }});
}

}  // namespace

// The baseline is the warm 36 × 80 solve: a cold one's time includes constructing the solver,
// whose page faults spread it widely.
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
        c.baseline = "qp/walking_qp_36x80/dense_qp/-/warm";
        plans.push_back({c, [=](Cell& cell) {
                            if (soft) measure<true>(cell, N, samples, repeats, warm);
                            else measure<false>(cell, N, samples, repeats, warm);
                          }});
      }
  add_file_cells(plans, options);
  return plans;
}

}  // namespace stride::bench
