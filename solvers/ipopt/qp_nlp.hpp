#pragma once
// A dense QP (solvers/qp/problem.hpp) as an ocp::Nlp, so that an NLP solver (Ipopt) can solve
// the same QPs as the dense QP solver, for comparisons:
//
//   min ½ xᵀHx + gᵀx  s.t.  lb ≤ x ≤ ub,  lbA ≤ A x ≤ ubA
//
// becomes f(w) = ½ wᵀHw + gᵀw, g(w) = A w with all m × n Jacobian entries and the n(n+1)/2
// entries of H's lower triangle as sparsity patterns (dense, zeros included), and the exact
// Hessian σH. For Ipopt, the options hessian_constant, jac_c_constant and jac_d_constant "yes"
// fit such problems.
#include <string>

#include <Eigen/Core>

#include <stride/ocp/nlp.hpp>
#include <stride/solvers/nlp_result.hpp>
#include <stride/solvers/qp/problem.hpp>

namespace stride::solvers {

class QpNlp final : public ocp::Nlp {
 public:
  /// Copies `problem`; throws std::invalid_argument naming the field whose size does not fit
  /// (H n × n, A m × n, lb, ub [n], lbA, ubA [m] with n = g.size(), m = lbA.size()).
  explicit QpNlp(qp::QpProblem problem, std::string name = "dense QP");

  const qp::QpProblem& problem() const { return problem_; }
  /// The starting point; by default 0 clipped to [lb, ub].
  void set_initial_guess(const Eigen::VectorXd& x);

  std::string name() const override;
  int n_variables() const override { return problem_.n(); }
  int n_constraints() const override { return problem_.m(); }
  void variable_bounds(double* lower, double* upper) const override;
  void constraint_bounds(double* lower, double* upper) const override;
  void initial_guess(double* w) const override;
  double objective(const double* w) override;
  void objective_gradient(const double* w, double* gradient) override;
  void constraints(const double* w, double* g) override;
  const ocp::Triplets& jacobian_pattern() const override { return jacobian_; }
  void jacobian_values(const double* w, double* values) override;
  bool has_hessian() const override { return true; }
  const ocp::Triplets& hessian_pattern() const override { return hessian_; }
  void hessian_values(const double* w, double sigma, const double* lambda, double* values) override;

 private:
  qp::QpProblem problem_;
  std::string name_;
  Eigen::VectorXd initial_guess_;  // [n]
  ocp::Triplets jacobian_;         // row-major over A
  ocp::Triplets hessian_;          // lower triangle, column by column
};

/// An NLP result's multipliers in the dense QP solver's convention (solvers/qp/dense_qp.hpp:
/// Hx + g − y_bounds − Aᵀy_constraints = 0, y ≥ 0 at a lower side), from the Ipopt convention
/// of nlp_result.hpp (∇f + Aᵀλ − z_lower + z_upper = 0): y_bounds = z_lower − z_upper,
/// y_constraints = −λ.
void to_qp_multipliers(const NlpResult& result, Eigen::VectorXd& y_bounds,
                       Eigen::VectorXd& y_constraints);

}  // namespace stride::solvers
