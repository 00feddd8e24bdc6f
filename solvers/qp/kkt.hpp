#pragma once
// KKT residuals of a candidate solution (x, y_bounds, y_constraints) of a QpProblem, independent
// of any solver. Multiplier convention (dense_qp.hpp):
//   H x + g − y_bounds − Aᵀ y_constraints = 0,  y ≥ 0 at a lower side, y ≤ 0 at an upper side.
#include <Eigen/Core>

#include "solvers/qp/problem.hpp"

namespace stride::solvers::qp {

struct KktResiduals {
  double stationarity = 0.0;         // ‖Hx + g − y_b − Aᵀy_c‖∞
  double primal_infeasibility = 0.0; // max violation of lb ≤ x ≤ ub, lbA ≤ Ax ≤ ubA (0 if feasible)
  double complementarity = 0.0;      // max y⁺·|x − lb| and y⁻·|ub − x| over finite sides
  double dual_sign_violation = 0.0;  // max y⁺ where lb = −inf, y⁻ where ub = +inf
  // Scales for the relative measures: 1 + the largest term of each sum.
  double stationarity_scale = 1.0;   // 1 + max(‖Hx‖∞, ‖g‖∞, ‖y_b‖∞, ‖Aᵀy_c‖∞)
  double primal_scale = 1.0;         // 1 + max(‖x‖∞, ‖Ax‖∞)

  /// The largest residual, stationarity and dual sign relative to stationarity_scale, primal
  /// infeasibility to primal_scale, complementarity to both.
  double max_scaled() const;
};

/// Products a residual evaluation needs, sized once, so that a caller need not allocate.
struct KktWorkspace {
  Eigen::VectorXd Hx;   // [n]
  Eigen::VectorXd Aty;  // Aᵀy_constraints [n]
  Eigen::VectorXd Ax;   // [m]
  KktWorkspace() = default;
  KktWorkspace(Eigen::Index n, Eigen::Index m) : Hx(n), Aty(n), Ax(m) {}
};

/// The residuals; sizes must match the problem (n = g.size(), m = lbA.size()). The products by
/// matrix-vector multiplication into `workspace` (sized n, m), so that a caller (the solver)
/// need not allocate; on return it holds Hx, Aᵀy_constraints and Ax.
KktResiduals kkt_residuals(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints, KktWorkspace& workspace);

/// The residuals from the products Hx, Aᵀy_constraints [n] and Ax [m] a caller (a solver)
/// already has, so that only the residual loops remain.
KktResiduals kkt_residuals_from_products(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_constraints,
                                         const Eigen::Ref<const Eigen::VectorXd>& Hx,
                                         const Eigen::Ref<const Eigen::VectorXd>& Aty,
                                         const Eigen::Ref<const Eigen::VectorXd>& Ax);

/// As above, with its own workspace (allocates).
KktResiduals kkt_residuals(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints);

}  // namespace stride::solvers::qp
