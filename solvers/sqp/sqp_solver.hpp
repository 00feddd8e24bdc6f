#pragma once
// SQP to convergence on the multiple-shooting NLP: Gauss-Newton (least-squares costs) or
// exact, regularised Hessian; each QP condensed and solved by the dense QP solver, warm-started
// from the previous iteration's working set; ℓ1-merit backtracking line search (Armijo on the
// merit's directional derivative ∇fᵀΔw − ρ‖c‖₁, ρ ≥ 1.1 ‖(λ⁺, ν⁺)‖∞; while ‖c‖₁ ≤ tolerance at
// the point and the trial, Armijo on f alone passes too); stops when feasibility, and
// stationarity and complementarity relative to 1 + ‖∇f‖∞, are below the tolerance.
#include <stride/solvers/nlp_result.hpp>
#include <stride/solvers/sqp/sqp_step.hpp>

namespace stride::solvers {

struct SqpOptions {
  SqpStepOptions step;
  int max_iterations = 200;
  double tolerance = 1e-8;     // on KktMeasures::scaled_max (dual measures relative to 1 + ‖∇f‖∞)
  /// When the line search stalls or the iteration limit is hit at a point within this KKT
  /// measure, the status is SolvedAcceptable (the function noise of an adaptive integrator such
  /// as CVODES can keep `tolerance` out of reach).
  double acceptable_tolerance = 1e-6;
  bool line_search = true;     // false: full steps
  double armijo = 1e-4;        // sufficient decrease fraction
  double backtracking = 0.5;   // step reduction per trial
  double min_step = 1e-10;     // NumericalFailure below this step length
  bool verbose = false;        // one line per iteration on stderr
};

class SqpSolver {
 public:
  /// Throws std::invalid_argument for invalid options (naming the field).
  SqpSolver(transcription::MultipleShooting& nlp, SqpOptions options = {});

  /// From the NLP's initial guess (multipliers zero), or from `warm`. Failures of the QP, of
  /// the line search or of an evaluation are reported in the status and message, not thrown.
  NlpResult solve(const NlpWarmStart* warm = nullptr);

  const SqpOptions& options() const { return options_; }
  /// The iteration's machinery (to observe the QPs: SqpStep::qp_observer).
  SqpStep& step() { return step_; }

 private:
  transcription::MultipleShooting& nlp_;
  SqpOptions options_;
  SqpStep step_;
};

}  // namespace stride::solvers
