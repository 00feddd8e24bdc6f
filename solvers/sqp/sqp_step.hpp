#pragma once
// One SQP iteration on the multiple-shooting NLP, shared by the SQP solver (sqp_solver.hpp)
// and the real-time iteration (real_time_iteration.hpp):
//
//   linearise  — the structured QP at (w, λ) (transcription::MultipleShooting::linearize), condensed
//                (everything that does not depend on x̄0);
//   solve      — embed Δx_0 = x̄0 − x_0, solve the dense QP (warm-started), expand the step Δw
//                and the QP multipliers λ⁺, ν⁺ to the whole trajectory;
//   kkt        — stationarity, feasibility and complementarity of the NLP at (w, λ, ν), from the
//                same linearisation;
//   merit      — the ℓ1 merit function φ(w) = f(w) + ρ‖c(w)‖₁ (equalities, violated
//                inequalities and bounds) for the line search.
#include <functional>
#include <memory>

#include <Eigen/Core>

#include <stride/transcription/multiple_shooting.hpp>
#include <stride/solvers/condensing/condenser.hpp>
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/soft_constraints.hpp>

namespace stride::solvers {

struct SqpStepOptions {
  ocp::HessianKind hessian = ocp::HessianKind::GaussNewton;
  /// Exact Hessian: when the condensed Hessian (the reduced Hessian of the QP) is not positive
  /// definite, δ·(1 + max diag) is added to its diagonal, δ starting here and growing 10× per
  /// failed factorisation (at most 12 times). Unchanged where it is: Newton's convergence kept.
  double hessian_regularization = 1e-8;
  /// Added to the diagonal of every control block R (Levenberg–Marquardt), both Hessians.
  double levenberg = 0.0;
  qp::QpSettings qp;
  /// ℓ1 soft constraints (solvers/qp/soft_constraints.hpp): > 0 lets the rows of the condensed
  /// QP (state bounds of stages 1..N, path constraints) be violated at this price per unit, so
  /// that an infeasible sample still gets a control; 0 keeps them hard. Control bounds stay hard.
  double soft_constraint_penalty = 0.0;
};

struct KktMeasures {
  double stationarity = 0.0;     // ‖∇f + Jᵀλ − ν‖∞
  double feasibility = 0.0;      // max violation of defects, x̄0, path constraints, bounds
  double complementarity = 0.0;  // max |multiplier| · distance to its active side
  double gradient_norm = 0.0;    // ‖∇f‖∞, the scale of the dual measures
  double max() const { return std::max({stationarity, feasibility, complementarity}); }
  /// The stopping measure: max(stationarity / s, feasibility, complementarity / s) with
  /// s = 1 + ‖∇f‖∞, so that a tolerance means the same for costs of any size.
  double scaled_max() const {
    const double s = 1.0 + gradient_norm;
    return std::max({stationarity / s, feasibility, complementarity / s});
  }
};

class SqpStep {
 public:
  SqpStep(transcription::MultipleShooting& nlp, SqpStepOptions options);

  transcription::MultipleShooting& nlp() { return nlp_; }
  const SqpStepOptions& options() const { return options_; }
  int n_variables() const { return nlp_.n_variables(); }
  int n_constraints() const { return nlp_.n_constraints(); }

  /// Linearises and condenses at (w, λ) — λ read only for the exact Hessian.
  void linearize(const Eigen::VectorXd& w, const Eigen::VectorXd& lambda);
  /// KKT measures of (w, λ, ν) at the last linearisation point.
  KktMeasures kkt(const Eigen::VectorXd& w, const Eigen::VectorXd& lambda,
                  const Eigen::VectorXd& nu) const;
  /// Embeds x̄0 (the NLP's initial state) and solves the QP; on success dw, λ⁺, ν⁺ are set.
  /// Warm-started from the previous solve's working set (shifted by a stage if `shifted`).
  const qp::QpResult& solve_qp(const Eigen::VectorXd& w, bool shifted = false);
  /// Whether the last QP violated softened rows, and by how much (0 with hard constraints).
  bool softened() const { return softened_; }
  double max_violation() const { return max_violation_; }
  /// Only the first control step (RTI feedback): valid after solve_qp.
  void first_control(Eigen::Ref<Eigen::VectorXd> du0) const;
  /// The step and its multipliers (call after a successful solve_qp).
  void expand();
  const Eigen::VectorXd& step() const { return dw_; }
  const Eigen::VectorXd& qp_lambda() const { return lambda_qp_; }
  const Eigen::VectorXd& qp_nu() const { return nu_qp_; }
  /// ∇fᵀΔw from the linearisation.
  double objective_slope() const;

  /// ℓ1 merit φ(w) = f(w) + ρ · violation(w); f and violation evaluated (may throw).
  double merit(const Eigen::VectorXd& w, double rho, double* objective = nullptr,
               double* violation = nullptr);

  /// Called with every condensed QP just before it is solved (e.g. to write it to a file,
  /// `--dump-qps`); empty by default.
  std::function<void(const qp::QpProblem&)> qp_observer;

  const Condenser& condenser() const { return condenser_; }
  const ocp::OcpQp& ocp_qp() const { return qp_; }

 private:
  void ensure_qp_solver();
  void apply_levenberg();

  transcription::MultipleShooting& nlp_;
  SqpStepOptions options_;
  ocp::OcpQp qp_;
  Condenser condenser_;
  std::unique_ptr<qp::DenseQpSolver> qp_solver_;
  std::unique_ptr<qp::SoftConstraintQpSolver> soft_solver_;
  qp::QpResult soft_view_;  // the soft solver's result in the hard solver's shape
  bool softened_ = false;
  double max_violation_ = 0.0;
  const qp::QpResult& run_qp(const qp::WorkingSet* warm);
  qp::WorkingSet working_set_, shifted_set_;
  bool have_working_set_ = false;
  const qp::QpResult* last_ = nullptr;
  Eigen::VectorXd dx0_, dw_, lambda_qp_, nu_qp_;
  Eigen::VectorXd g_, g_lower_, g_upper_, w_lower_, w_upper_;  // merit evaluation
};

}  // namespace stride::solvers
