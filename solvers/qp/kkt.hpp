#pragma once
// KKT residuals of a candidate solution (x, y_bounds, y_constraints) of a QpProblem, independent
// of any solver. Multiplier convention (dense_qp.hpp):
//   H x + g − y_bounds − Aᵀ y_constraints = 0,  y ≥ 0 at a lower side, y ≤ 0 at an upper side.
#include <Eigen/Core>

#include <stride/solvers/qp/problem.hpp>

namespace stride::solvers::qp {

//
// The absolute residuals are those of the data as given. The relative ones are what a solver's
// "solved" is judged by (DenseQpSolver's final check), each invariant under scaling a row, the
// objective or the variables' bounds, so that no row is soft because its coefficients are small:
//   stationarity     ‖Hx + g − y_b − Aᵀy_c‖∞ / S,  S = max(‖Hx‖∞, ‖g‖∞, ‖y_b‖∞, ‖Aᵀy_c‖∞)
//   primal           per side, violation / s_c,  s_c = ‖n_c‖₂ (1 + ‖x‖∞) + |b_c|
//                    (n_c the row of A or the unit normal of a bound, b_c the side's bound)
//   complementarity  per side with y ≠ 0, min(|y_c| ‖n_c‖₂ / S, gap_c / s_c): a multiplier that
//                    matters in stationarity must sit on a side that is active at the row's scale
//   dual sign        per side, |y_c| ‖n_c‖₂ / S where y_c has the sign of an infinite side.
struct KktResiduals {
  double stationarity = 0.0;         // ‖Hx + g − y_b − Aᵀy_c‖∞
  double primal_infeasibility = 0.0; // max violation of lb ≤ x ≤ ub, lbA ≤ Ax ≤ ubA (0 if feasible)
  double complementarity = 0.0;      // max y⁺·|x − lb| and y⁻·|ub − x| over finite sides
  double dual_sign_violation = 0.0;  // max y⁺ where lb = −inf, y⁻ where ub = +inf
  double stationarity_relative = 0.0;
  double primal_relative = 0.0;
  double complementarity_relative = 0.0;
  double dual_sign_relative = 0.0;

  /// The largest relative residual.
  double max_scaled() const;
};

/// Products a residual evaluation needs, sized once, so that a caller need not allocate.
struct KktWorkspace {
  Eigen::VectorXd Hx;        // [n]
  Eigen::VectorXd Aty;       // Aᵀy_constraints [n]
  Eigen::VectorXd Ax;        // [m]
  Eigen::VectorXd row_norm;  // ‖A_k‖₂ [m]
  KktWorkspace() = default;
  KktWorkspace(Eigen::Index n, Eigen::Index m) : Hx(n), Aty(n), Ax(m), row_norm(m) {}
};

/// The residuals; sizes must match the problem (n = g.size(), m = lbA.size()). The products by
/// matrix-vector multiplication into `workspace` (sized n, m), so that a caller (the solver)
/// need not allocate; on return it holds Hx, Aᵀy_constraints and Ax.
KktResiduals kkt_residuals(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints, KktWorkspace& workspace);

/// The residuals from the products Hx, Aᵀy_constraints [n], Ax [m] and the row norms ‖A_k‖₂ [m]
/// a caller (a solver) already has, so that only the residual loops remain.
KktResiduals kkt_residuals_from_products(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_constraints,
                                         const Eigen::Ref<const Eigen::VectorXd>& Hx,
                                         const Eigen::Ref<const Eigen::VectorXd>& Aty,
                                         const Eigen::Ref<const Eigen::VectorXd>& Ax,
                                         const Eigen::Ref<const Eigen::VectorXd>& row_norm);

/// As above, with its own workspace (allocates).
KktResiduals kkt_residuals(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints);

}  // namespace stride::solvers::qp
