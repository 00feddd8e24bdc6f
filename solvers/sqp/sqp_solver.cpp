#include <stride/solvers/sqp/sqp_solver.hpp>

#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <stride/platform/stopwatch.hpp>

namespace stride::solvers {

namespace {
using Eigen::VectorXd;

void check_options(const SqpOptions& o) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("SQP options: " + what); };
  if (o.max_iterations < 0) fail("max_iterations must be >= 0");
  if (!(o.tolerance > 0)) fail("tolerance must be > 0");
  if (!(o.acceptable_tolerance >= o.tolerance)) fail("acceptable_tolerance must be >= tolerance");
  if (!(o.armijo > 0 && o.armijo < 0.5)) fail("armijo must be in (0, 0.5)");
  if (!(o.backtracking > 0 && o.backtracking < 1)) fail("backtracking must be in (0, 1)");
  if (!(o.min_step > 0 && o.min_step < 1)) fail("min_step must be in (0, 1)");
}

SolveStatus qp_failure_status(qp::QpStatus status) {
  return status == qp::QpStatus::Infeasible ? SolveStatus::Infeasible : SolveStatus::NumericalFailure;
}
}  // namespace

SqpSolver::SqpSolver(transcription::MultipleShooting& nlp, SqpOptions options)
    : nlp_(nlp), options_((check_options(options), options)), step_(nlp, options.step) {}

NlpResult SqpSolver::solve(const NlpWarmStart* warm) {
  const platform::Stopwatch stopwatch;
  const int n = nlp_.n_variables(), m = nlp_.n_constraints();
  NlpResult r;
  r.solver_status = "sqp";
  VectorXd w(n), lambda = VectorXd::Zero(m), nu = VectorXd::Zero(n);
  const auto finish = [&](SolveStatus status, std::string message) -> NlpResult {
    r.status = status;
    r.message = std::move(message);
    r.w = w;
    r.lambda = lambda;
    r.z_lower = nu.cwiseMax(0.0);
    r.z_upper = (-nu).cwiseMax(0.0);
    try {
      r.objective = nlp_.objective(w.data());
    } catch (const std::exception&) {
      r.objective = std::numeric_limits<double>::quiet_NaN();
    }
    r.time_ms = stopwatch.elapsed_ms();
    r.compile_ms = stopwatch.compile_ms();
    return r;
  };
  if (warm) {
    if (warm->w.size() != n || warm->lambda.size() != m || warm->z_lower.size() != n || warm->z_upper.size() != n) {
      w.setZero();
      return finish(SolveStatus::InvalidInput, nlp_.name() + ": the warm start has the wrong size (needs w, z_lower, z_upper [" +
                                                   std::to_string(n) + "], lambda [" + std::to_string(m) + "])");
    }
    w = warm->w;
    lambda = warm->lambda;
    nu = warm->z_lower - warm->z_upper;
  } else {
    nlp_.initial_guess(w.data());
  }
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(w(i)))
      return finish(SolveStatus::InvalidInput, nlp_.name() + ": the starting point w[" + std::to_string(i) + "] is not finite");

  double rho = 0.0;
  for (int iteration = 0;; ++iteration) {
    r.iterations = iteration;
    try {
      step_.linearize(w, lambda);
    } catch (const std::exception& e) {
      return finish(SolveStatus::EvaluationError, "SQP iteration " + std::to_string(iteration) + ": " + e.what());
    }
    const KktMeasures kkt = step_.kkt(w, lambda, nu);
    r.primal_infeasibility = kkt.feasibility;
    r.dual_infeasibility = kkt.stationarity;
    r.kkt_inf = kkt.max();
    if (kkt.scaled_max() <= options_.tolerance) return finish(SolveStatus::Solved, "");
    const bool acceptable = kkt.scaled_max() <= options_.acceptable_tolerance;
    if (iteration == options_.max_iterations)
      return finish(acceptable ? SolveStatus::SolvedAcceptable : SolveStatus::IterationLimit, "SQP: " + std::to_string(iteration) + " iterations, scaled KKT residual " +
                                                     std::to_string(kkt.scaled_max()) + " > tolerance");
    const qp::QpResult& qp = step_.solve_qp(w);
    // An inaccurate QP still gives a step (the line search and the NLP's own KKT test judge it).
    if (qp.status != qp::QpStatus::Solved && qp.status != qp::QpStatus::Inaccurate)
      return finish(qp_failure_status(qp.status), "SQP iteration " + std::to_string(iteration) + ": the QP is " +
                                                      qp::to_string(qp.status) + ": " + qp.message);
    step_.expand();
    const VectorXd& dw = step_.step();
    double alpha = 1.0;
    if (options_.line_search) {
      rho = std::max(rho, 1.1 * std::max(step_.qp_lambda().cwiseAbs().maxCoeff(), step_.qp_nu().cwiseAbs().maxCoeff()));
      double violation = 0.0, objective0 = 0.0, merit0 = 0.0;
      try {
        merit0 = step_.merit(w, rho, &objective0, &violation);
      } catch (const std::exception& e) {
        return finish(SolveStatus::EvaluationError, "SQP iteration " + std::to_string(iteration) + ": " + e.what());
      }
      const double objective_slope = step_.objective_slope();
      const double slope = objective_slope - rho * violation;
      // Within the feasibility tolerance ρ‖c‖₁ is rounding noise times ρ, and can hide the
      // objective's decrease from the merit test (a linearly converging Gauss–Newton SQP gets
      // there before its stationarity does): a step that stays that feasible passes on the
      // objective's own Armijo test (the switching condition of filter line searches). ‖c‖₁ sums
      // every row and bound, so this is stricter than the max-norm feasibility tolerance.
      const double feasible = options_.tolerance;
      const bool f_step = violation <= feasible && objective_slope < 0;
      for (;;) {
        double merit = std::numeric_limits<double>::infinity(), objective = merit, trial_violation = merit;
        try {
          merit = step_.merit(w + alpha * dw, rho, &objective, &trial_violation);
        } catch (const std::exception&) {  // an evaluation failed at the trial point: shorter step
        }
        if (merit <= merit0 + options_.armijo * alpha * std::min(slope, 0.0)) break;
        if (f_step && trial_violation <= feasible &&
            objective <= objective0 + options_.armijo * alpha * objective_slope)
          break;
        alpha *= options_.backtracking;
        if (alpha < options_.min_step)
          return finish(acceptable ? SolveStatus::SolvedAcceptable : SolveStatus::NumericalFailure,
                        "SQP iteration " + std::to_string(iteration) + ": the line search found no decrease of the l1 merit function");
      }
    }
    if (options_.verbose)
      std::fprintf(stderr, "sqp %4d  stat %9.2e  feas %9.2e  compl %9.2e  qp_it %4d  alpha %8.2e  rho %8.2e\n",
                   iteration, kkt.stationarity, kkt.feasibility, kkt.complementarity, qp.iterations, alpha, rho);
    w += alpha * dw;
    lambda += alpha * (step_.qp_lambda() - lambda);
    nu += alpha * (step_.qp_nu() - nu);
  }
}

}  // namespace stride::solvers
