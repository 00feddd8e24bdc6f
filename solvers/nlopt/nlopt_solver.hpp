#pragma once
// The NLopt backend (issue 18): an ocp::Nlp solved by one of NLopt's gradient-based local
// algorithms (Debian's libnlopt-cxx-dev, NLopt 2.7), through its C interface. NLopt's headers
// stay in nlopt_solver.cpp.
//
//   stride::solvers::NloptOptions options;
//   options.set("algorithm", "slsqp").set("ftol_rel", 1e-12);
//   const NlpResult result = stride::solvers::NloptSolver(options).solve(nlp);
//
// Algorithms:
//   slsqp   sequential least squares QP (Kraft): equality and inequality constraints, a BFGS
//           Hessian. Dense: it stores and factorises n × n and (m + n) × n matrices per
//           iteration, O(n³) time and O(n (n + m)) memory — sensible up to a few hundred
//           variables (cart-pole N = 20: 104, the hanging chain NMF 3, N = 15: 231).
//   mma, ccsaq   Svanberg's moving asymptotes and its quadratic variant: inequality
//           constraints only, so not for an Nlp with equalities (multiple shooting has them).
//
// The Nlp's rows become NLopt constraints: g_i = l_i (l_i = u_i) an equality g − l = 0, each
// finite side of a range an inequality (g − u ≤ 0, l − g ≤ 0), all with the Jacobian's values
// scattered into NLopt's dense gradient rows; variable bounds are NLopt's bounds. NLopt returns
// no multipliers: stride estimates them at the solution by least squares on the stationarity
// ∇f + ∂gᵀλ − z_lower + z_upper = 0 over the constraints and bounds active there (within
// `active_tolerance`), the bound multipliers taking what the constraints leave in their rows
// (a wrong-signed one is left in the residual), and reports primal_infeasibility,
// dual_infeasibility and kkt_inf from them as Ipopt's backend does.
//
// NLopt minimises f scaled so that its gradient at the start is at most 100 (as Ipopt's
// nlp_scaling_max_gradient); SLSQP, which may stop on a small change of f with a stale BFGS
// matrix, is restarted from its point (up to `restarts` times) while the KKT conditions do not
// hold and f still decreases. The objective reported is f itself.
//
// Statuses: NLopt's result by name in solver_status ("FTOL_REACHED", …). A stop on ftol, xtol,
// stopval or success is Solved when the point meets the constraints to `constraint_tolerance`
// and is a KKT point (kkt_inf — stationarity, complementarity, the multipliers' signs — at most
// dual_tolerance · max(1, ‖∇f‖∞)); SolvedAcceptable
// when feasible but not stationary, and for ROUNDOFF_LIMITED; NumericalFailure when infeasible
// (saying by how much); MAXEVAL_REACHED IterationLimit; MAXTIME_REACHED
// TimeLimit; an evaluation that throws stops NLopt (it cannot cut a step back) and is
// EvaluationError with the exception's message; INVALID_ARGS (and options stride refuses)
// InvalidInput; the rest NumericalFailure. iterations: NLopt's count of objective evaluations.
#include <string>
#include <string_view>

#include <stride/ocp/nlp.hpp>
#include <stride/solvers/nlp_result.hpp>

namespace stride::solvers {

/// NLopt's settings by name; set() throws std::invalid_argument naming an unknown option or a
/// bad value.
struct NloptOptions {
  std::string algorithm = "slsqp";    // slsqp, mma or ccsaq
  double ftol_rel = 1e-12;            // relative change of f that stops
  double ftol_abs = 0.0;              // absolute change of the scaled f (0: not used)
  double xtol_rel = 1e-10;            // relative change of w
  double constraint_tolerance = 1e-8;  // NLopt's per-constraint tolerance; also Solved's feasibility
  int max_evaluations = 20000;        // of the objective, over all restarts (0: no limit)
  double max_time_s = 0.0;            // wall time, over all restarts (0: no limit)
  double active_tolerance = 1e-6;     // a constraint or bound this close is active (multipliers)
  double dual_tolerance = 1e-6;       // Solved: kkt_inf ≤ this · max(1, ‖∇f‖∞)
  int restarts = 20;                  // SLSQP restarts from its point while not stationary

  NloptOptions& set(std::string_view name, double value);
  NloptOptions& set(std::string_view name, std::string_view value);
  /// The names set() takes.
  static constexpr std::string_view names =
      "algorithm, ftol_rel, ftol_abs, xtol_rel, constraint_tolerance, max_evaluations, max_time_s, active_tolerance, "
      "dual_tolerance, restarts";
};

class NloptSolver {
 public:
  explicit NloptSolver(NloptOptions options = {}) : options_(std::move(options)) {}

  /// Solves `nlp` from its initial guess. Checks the Nlp's data first (sizes, sparsity indices,
  /// bounds, a finite initial guess): a failure is InvalidInput naming the field and index.
  NlpResult solve(ocp::Nlp& nlp);

  const NloptOptions& options() const { return options_; }

 private:
  NloptOptions options_;
};

}  // namespace stride::solvers
