#pragma once
// Multiple-shooting transcription of an OCP (ocp/) into a sparse NLP (ocp/nlp.hpp), over an
// integrator (integrators/): the layer above both.
//
//   w = [x_0, u_0, x_1, u_1, …, u_{N−1}, x_N]
//   min  Σ_k ½ Σ w_k r_k(x_k, u_k, p_k)² + ½ Σ w_N r_N(x_N, p_N)²
//   s.t. x_0 − x̄0 = 0                                   (x̄0 a parameter: set_initial_state)
//        F(x_k, u_k, p_k; T_k) − x_{k+1} = 0            (defects, k = 0..N−1)
//        h_lower ≤ h(x_k, u_k, p_k) ≤ h_upper          (path constraints, k = 0..N−1)
//        x bounds on x_1..x_N, u bounds on u_0..u_{N−1}  (x_0 is fixed by its constraint)
//
// Constraint rows: [x_0 − x̄0 (nx)], then per stage k [defect_k (nx), h_k (nh)].
// Jacobian and Hessian-of-the-Lagrangian patterns are fixed: dense per-stage blocks, assembled
// from the model's generated functions (ocp_functions.hpp) and the integrator's sensitivities.
// `linearize` gives the same derivatives in stage structure (ocp_qp.hpp) for SQP.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <stride/integrators/integrator.hpp>
#include <stride/ocp/nlp.hpp>
#include <stride/ocp/ocp_functions.hpp>
#include <stride/ocp/ocp_qp.hpp>
#include <stride/ocp/problem.hpp>

namespace stride::transcription {

// The OCP layer below, by name.
using ocp::Bounds;
using ocp::HessianKind;
using ocp::Model;
using ocp::Nlp;
using ocp::OcpDimensions;
using ocp::OcpFunctions;
using ocp::OcpQp;
using ocp::OcpQpStage;
using ocp::Problem;
using ocp::ProblemData;
using ocp::Triplets;


class MultipleShooting : public Nlp {
 public:
  MultipleShooting(ProblemData problem, std::shared_ptr<OcpFunctions> functions,
                   std::shared_ptr<integrators::Integrator> integrator);

  const ProblemData& problem() const { return problem_; }
  const OcpDimensions& dims() const { return problem_.dims; }
  int horizon() const { return problem_.horizon; }
  integrators::Integrator& integrator() { return *integrator_; }
  OcpFunctions& functions() { return *functions_; }

  // Layout of w and of the constraint rows.
  int x_offset(int stage) const { return stage * dims().nz(); }
  int u_offset(int stage) const { return stage * dims().nz() + dims().nx; }
  int stage_row(int stage) const { return dims().nx + stage * (dims().nx + dims().nh); }

  /// The measured state x̄0; rejects a non-finite entry (ProblemError naming it), so a NaN
  /// never reaches a solver. No rebuild: the constraint's value changes, not its pattern.
  void set_initial_state(const Eigen::Ref<const Eigen::VectorXd>& x0);
  const Eigen::VectorXd& initial_state() const { return problem_.x0; }
  /// The parameters of stage k [np].
  void set_parameters(int stage, const Eigen::Ref<const Eigen::VectorXd>& p);
  /// Bounds of the controls of stage k [nu] and of its path constraints [nh], between solves
  /// (an MPC whose constraints follow a schedule); checked like Problem's. No rebuild.
  void set_control_bounds(int stage, const Eigen::Ref<const Eigen::VectorXd>& lower,
                          const Eigen::Ref<const Eigen::VectorXd>& upper);
  void set_constraint_bounds(int stage, const Eigen::Ref<const Eigen::VectorXd>& lower,
                             const Eigen::Ref<const Eigen::VectorXd>& upper);

  /// What hessian_values() returns to an NLP solver (Ipopt): the exact Hessian of the
  /// Lagrangian (the default; needs the integrator's second derivatives), or σ Σ JᵀWJ of the
  /// least-squares costs, which any integrator supports — for Ipopt with CVODES a far better
  /// approximation than limited-memory BFGS.
  void set_nlp_hessian(HessianKind kind) { nlp_hessian_ = kind; }
  HessianKind nlp_hessian() const { return nlp_hessian_; }

  /// The starting point: default x_k = x̄0 and u_k = 0 clipped to its bounds.
  void set_initial_guess(const Eigen::Ref<const Eigen::VectorXd>& w);
  /// w with every x_k = x (k = 0..N) and every u_k = u.
  Eigen::VectorXd constant_guess(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& u) const;
  /// Moves w one stage forward (x_k ← x_{k+1}, u_k ← u_{k+1}); the last control is kept and
  /// x_N = F(x_{N−1}, u_{N−1}) from the shifted values, the usual MPC initialisation.
  void shift(Eigen::Ref<Eigen::VectorXd> w);
  /// Shifts constraint multipliers the same way (the new last stage's copies the old last).
  void shift_multipliers(Eigen::Ref<Eigen::VectorXd> lambda) const;
  /// Shifts bound multipliers [n_variables] like w (the last stage's are kept).
  void shift_bound_multipliers(Eigen::Ref<Eigen::VectorXd> nu) const;

  /// The structured QP of one SQP iteration at w (deltas; see ocp_qp.hpp). With
  /// HessianKind::Exact, `lambda` (Nlp constraint multipliers, Ipopt's sign) weighs the
  /// constraint curvature. Bounds are shifted to the step: lbu − u_k ≤ Δu_k ≤ ubu − u_k, etc.
  /// A stage whose inputs (x_k, u_k, p_k, weights, duration, Hessian kind, multipliers) are
  /// bitwise those of its previous linearisation is not evaluated again: its derivatives are
  /// copied (a linear MPC linearises at w = 0 with references that rarely change).
  void linearize(const Eigen::VectorXd& w, HessianKind hessian, const Eigen::VectorXd* lambda,
                 OcpQp& qp);

  // Nlp
  std::string name() const override;
  int n_variables() const override { return n_variables_; }
  int n_constraints() const override { return n_constraints_; }
  void variable_bounds(double* lower, double* upper) const override;
  void constraint_bounds(double* lower, double* upper) const override;
  void initial_guess(double* w) const override;
  double objective(const double* w) override;
  void objective_gradient(const double* w, double* gradient) override;
  void constraints(const double* w, double* g) override;
  const Triplets& jacobian_pattern() const override { return jacobian_pattern_; }
  void jacobian_values(const double* w, double* values) override;
  bool has_hessian() const override {
    return nlp_hessian_ == HessianKind::GaussNewton || integrator_->has_hessian();
  }
  const Triplets& hessian_pattern() const override { return hessian_pattern_; }
  void hessian_values(const double* w, double sigma, const double* lambda,
                      double* values) override;

 private:
  const double* parameters(int k) const { return problem_.parameters.col(k).data(); }
  // Integrates every stage at w (with sensitivities if asked); cached for the last w.
  void simulate(const double* w, bool sensitivities);

  ProblemData problem_;
  std::shared_ptr<OcpFunctions> functions_;
  std::shared_ptr<integrators::Integrator> integrator_;
  int n_variables_ = 0, n_constraints_ = 0;
  Triplets jacobian_pattern_, hessian_pattern_;
  Eigen::VectorXd initial_guess_;
  HessianKind nlp_hessian_ = HessianKind::Exact;

  // Per stage k < N: F(x_k, u_k), A_k, B_k at the cached w.
  Eigen::MatrixXd next_;           // [nx × N]
  std::vector<Eigen::MatrixXd> A_, B_;
  Eigen::VectorXd cached_w_;
  bool cached_values_ = false, cached_sensitivities_ = false;
  // linearize's memo per stage k = 0..N: the inputs of its last evaluation and their results.
  struct StageMemo {
    Eigen::VectorXd inputs;  // [x, u, p, weights, duration, Hessian kind, multipliers]
    bool valid = false;
    Eigen::VectorXd next, gradient, h;       // F(x, u), the cost gradient, h(x, u)
    Eigen::MatrixXd A, B, hessian, h_jacobian;
  };
  std::vector<StageMemo> memo_;
  Eigen::VectorXd memo_key_;  // scratch: this linearisation's inputs of one stage
  // Writes stage k's inputs into memo_key_; true if they equal the memo's (which is then valid).
  bool memo_hit(int k, const double* w, HessianKind hessian, const Eigen::VectorXd* lambda);
  // Scratch.
  Eigen::VectorXd gradient_, h_, mu_;
  Eigen::MatrixXd hessian_, dynamics_hessian_, h_jacobian_;
};

/// A transcription of `problem` with its model's functions evaluated by `backend` and the
/// given integrator.
template <Model M>
std::unique_ptr<MultipleShooting> make_multiple_shooting(
    const Problem<M>& problem, std::shared_ptr<integrators::Integrator> integrator,
    codegen::Backend backend = codegen::Backend::Jit) {
  return std::make_unique<MultipleShooting>(
      problem.data(), std::make_shared<OcpFunctions>(OcpFunctions::of(problem.model(), backend)),
      std::move(integrator));
}

}  // namespace stride::transcription
