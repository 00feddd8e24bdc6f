// The ocp suite: one open-loop solve of each standard problem (catalogue/standard_problems.hpp:
// the cart-pole swing-up, acados' hanging chain NMF 1–8, and the problems a program registered)
// from its initial guess, by
//   ipopt        Ipopt with the exact Hessian (erk) or limited memory (cvodes: no second derivatives);
//   ipopt_lbfgs  Ipopt with limited memory whatever the integrator;
//   sqp_gn       stride's SQP, Gauss–Newton Hessian;   sqp_exact  the exact Hessian (erk);
//   nlopt        NLopt's SLSQP (dense: problems of at most 400 variables, 150 with --quick, else skipped);
// with the problem's RK4 (erk) and CVODES (the cart-pole and the chain NMF 3; --quick: erk only,
// and no ipopt_lbfgs). The first solve of each cell is untimed (it compiles
// what is built on first use, such as the ERK's exact Hessian); the following `repeat` solves are
// timed, each from the initial guess, by the same solver object (built before timing). The chain cells form a sweep over the state size nx.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <stride/bench/problem_cache.hpp>
#include <stride/bench/sampler.hpp>
#include <stride/bench/suites.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/nlopt/nlopt_solver.hpp>
#include <stride/solvers/sqp/sqp_solver.hpp>

namespace stride::bench {

namespace {

constexpr int kNloptMaxVariables = 400, kNloptMaxVariablesQuick = 150;

// The solver, built (its workspace allocated) before the timed solves; each solve starts from the
// NLP's initial guess.
class OpenLoopSolver {
 public:
  OpenLoopSolver(const std::string& solver, transcription::MultipleShooting& nlp) : nlp_(nlp) {
    if (solver == "ipopt" || solver == "ipopt_lbfgs") {
      solvers::IpoptOptions options;
      if (solver == "ipopt_lbfgs") options.set("hessian_approximation", std::string("limited-memory"));
      ipopt_.emplace(options);
    } else if (solver == "nlopt") {
      nlopt_.emplace();
    } else {
      solvers::SqpOptions options;
      options.step.hessian = solver == "sqp_exact" ? ocp::HessianKind::Exact : ocp::HessianKind::GaussNewton;
      sqp_.emplace(nlp, options);
    }
  }
  solvers::NlpResult solve() { return ipopt_ ? ipopt_->solve(nlp_) : nlopt_ ? nlopt_->solve(nlp_) : sqp_->solve(); }

 private:
  transcription::MultipleShooting& nlp_;
  std::optional<solvers::IpoptSolver> ipopt_;
  std::optional<solvers::NloptSolver> nlopt_;
  std::optional<solvers::SqpSolver> sqp_;
};

void record(Cell& cell, const solvers::NlpResult& r) {
  cell.status = solvers::succeeded(r.status) ? "solved" : "failed";
  cell.message = solvers::succeeded(r.status) ? "" : std::string(solvers::to_string(r.status)) + ": " + r.message;
  cell.iterations = r.iterations;
  cell.objective = r.objective;
  cell.stationarity = r.dual_infeasibility;
  cell.primal_infeasibility = r.primal_infeasibility;
}

void measure_solve(Cell& cell, SharedProblem& shared, const std::string& solver, int repeats, int nlopt_limit) {
  transcription::MultipleShooting& nlp = *shared.get(cell).nlp;
  cell.size["n_variables"] = nlp.n_variables();
  cell.size["n_constraints"] = nlp.n_constraints();
  if (solver == "nlopt" && nlp.n_variables() > nlopt_limit) {
    cell.status = "skipped";
    cell.message = "NLopt's SLSQP is dense (O(n³) per iteration): run for at most " + std::to_string(nlopt_limit) +
                   " variables" + (nlopt_limit < kNloptMaxVariables ? " with --quick" : "");
    return;
  }
  const platform::Stopwatch first;
  OpenLoopSolver open_loop(solver, nlp);
  record(cell, open_loop.solve());  // untimed: what is built on first use
  cell.compile_ms += first.compile_ms();
  Sampler sampler(repeats);
  for (int r = 0; r < repeats; ++r) {
    sampler.begin();
    const solvers::NlpResult result = open_loop.solve();
    sampler.end();
    record(cell, result);
  }
  sampler.finish(cell);
  cell.repeats = repeats;
}

}  // namespace

std::vector<CellPlan> plan_ocp_suite(const SuiteOptions& options) {
  std::vector<CellPlan> plans;
  const int repeats = options.repeats(5, 1);
  const int nlopt_limit = options.quick ? kNloptMaxVariablesQuick : kNloptMaxVariables;
  for (const catalogue::StandardProblemInfo& info : catalogue::standard_problems()) {
    const int masses = shipped_chain_masses(info.name);
    const bool chain = masses > 0;
    if (options.quick && chain && masses > 3) continue;
    for (const std::string integrator : {"erk", "cvodes"}) {
      // CVODES is timed where it answers a question (its limited-memory Ipopt needs thousands of
      // iterations): the cart-pole, and the chain NMF 3 unless --quick.
      if (integrator == "cvodes" && info.name != "cart_pole" && (options.quick || info.name != "hanging_chain_3")) continue;
      if (options.quick && integrator == "cvodes") continue;
      auto shared = std::make_shared<SharedProblem>(info.name, integrator);
      for (const std::string solver : {"ipopt", "ipopt_lbfgs", "sqp_gn", "sqp_exact", "nlopt"}) {
        if (integrator == "cvodes" && (solver == "sqp_exact" || solver == "ipopt_lbfgs")) continue;  // no exact Hessian
        if (options.quick && solver == "ipopt_lbfgs") continue;
        Cell c;
        c.suite = "ocp";
        c.problem = info.name;
        c.solver = solver;
        c.integrator = integrator;
        c.baseline = "ocp/cart_pole/ipopt/erk/-";
        if (chain) {
          c.size["nmf"] = masses;
          c.size["nx"] = 6 * masses;
          c.sweep = "nx";
        }
        plans.push_back({c, [=](Cell& cell) { measure_solve(cell, *shared, solver, repeats, nlopt_limit); }});
      }
    }
  }
  return plans;
}

}  // namespace stride::bench
