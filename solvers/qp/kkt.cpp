#include "solvers/qp/kkt.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stride::solvers::qp {
namespace {

void check_size(const char* what, Eigen::Index size, Eigen::Index expected) {
  if (size != expected)
    throw std::invalid_argument(std::string("kkt_residuals: ") + what + " has size " + std::to_string(size) +
                                ", expected " + std::to_string(expected));
}

// Contribution of one side pair lo ≤ v ≤ hi with multiplier y to the primal, complementarity and
// dual sign residuals.
inline void side_residuals(double v, double lo, double hi, double y, KktResiduals& k) {
  k.primal_infeasibility = std::max({k.primal_infeasibility, lo - v, v - hi});
  if (y == 0.0) return;  // an inactive side adds no complementarity or dual sign residual
  const double y_lower = std::max(y, 0.0), y_upper = std::max(-y, 0.0);
  if (std::isfinite(lo))
    k.complementarity = std::max(k.complementarity, y_lower * std::abs(v - lo));
  else
    k.dual_sign_violation = std::max(k.dual_sign_violation, y_lower);
  if (std::isfinite(hi))
    k.complementarity = std::max(k.complementarity, y_upper * std::abs(hi - v));
  else
    k.dual_sign_violation = std::max(k.dual_sign_violation, y_upper);
}

}  // namespace

double KktResiduals::max_scaled() const {
  return std::max({stationarity / stationarity_scale, dual_sign_violation / stationarity_scale,
                   primal_infeasibility / primal_scale,
                   complementarity / (stationarity_scale * primal_scale)});
}

KktResiduals kkt_residuals(const QpProblem& p, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints, KktWorkspace& workspace) {
  const Eigen::Index n = p.g.size(), m = p.lbA.size();
  check_size("H rows", p.H.rows(), n);
  check_size("H cols", p.H.cols(), n);
  check_size("lb", p.lb.size(), n);
  check_size("ub", p.ub.size(), n);
  check_size("ubA", p.ubA.size(), m);
  check_size("x", x.size(), n);
  check_size("y_bounds", y_bounds.size(), n);
  check_size("y_constraints", y_constraints.size(), m);
  check_size("workspace.Hx", workspace.Hx.size(), n);
  check_size("workspace.Aty", workspace.Aty.size(), n);
  check_size("workspace.Ax", workspace.Ax.size(), m);
  workspace.Hx.noalias() = p.H * x;
  if (m > 0) {
    check_size("A rows", p.A.rows(), m);
    check_size("A cols", p.A.cols(), n);
    workspace.Aty.noalias() = p.A.transpose() * y_constraints;
    workspace.Ax.noalias() = p.A * x;
  } else {
    workspace.Aty.setZero();
  }
  return kkt_residuals_from_products(p, x, y_bounds, y_constraints, workspace.Hx, workspace.Aty, workspace.Ax);
}

KktResiduals kkt_residuals_from_products(const QpProblem& p, const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_constraints,
                                         const Eigen::Ref<const Eigen::VectorXd>& Hx,
                                         const Eigen::Ref<const Eigen::VectorXd>& Aty,
                                         const Eigen::Ref<const Eigen::VectorXd>& Ax) {
  const Eigen::Index n = p.g.size(), m = p.lbA.size();
  check_size("lb", p.lb.size(), n);
  check_size("ub", p.ub.size(), n);
  check_size("ubA", p.ubA.size(), m);
  check_size("x", x.size(), n);
  check_size("y_bounds", y_bounds.size(), n);
  check_size("y_constraints", y_constraints.size(), m);
  check_size("Hx", Hx.size(), n);
  check_size("Aty", Aty.size(), n);
  check_size("Ax", Ax.size(), m);
  KktResiduals k;
  // Stationarity: Hx + g − y_b − Aᵀy_c.
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    scale = std::max({scale, std::abs(Hx(i)), std::abs(p.g(i)), std::abs(y_bounds(i)), std::abs(Aty(i))});
    k.stationarity = std::max(k.stationarity, std::abs(Hx(i) + p.g(i) - y_bounds(i) - Aty(i)));
  }
  k.stationarity_scale = 1.0 + scale;
  double primal_scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    side_residuals(x(i), p.lb(i), p.ub(i), y_bounds(i), k);
    primal_scale = std::max(primal_scale, std::abs(x(i)));
  }
  for (Eigen::Index j = 0; j < m; ++j) {
    side_residuals(Ax(j), p.lbA(j), p.ubA(j), y_constraints(j), k);
    primal_scale = std::max(primal_scale, std::abs(Ax(j)));
  }
  k.primal_scale = 1.0 + primal_scale;
  return k;
}

KktResiduals kkt_residuals(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints) {
  KktWorkspace workspace(problem.g.size(), problem.lbA.size());
  return kkt_residuals(problem, x, y_bounds, y_constraints, workspace);
}

}  // namespace stride::solvers::qp
