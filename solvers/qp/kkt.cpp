#include <stride/solvers/qp/kkt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace stride::solvers::qp {
namespace {

constexpr double kTiny = std::numeric_limits<double>::min();  // a scale of 0 divides by this

void check_size(const char* what, Eigen::Index size, Eigen::Index expected) {
  if (size != expected)
    throw std::invalid_argument(std::string("kkt_residuals: ") + what + " has size " + std::to_string(size) +
                                ", expected " + std::to_string(expected));
}

// The primal, complementarity and dual sign residuals of one side pair lo ≤ v ≤ hi of a row (or
// bound) with normal norm `norm` and multiplier y, absolute and relative (kkt.hpp).
struct SideResiduals {
  KktResiduals& k;
  double x_scale;      // 1 + ‖x‖∞
  double dual_scale;   // S

  void add(double v, double lo, double hi, double y, double norm) const {
    const auto row_scale = [&](double b) { return norm * x_scale + (std::isfinite(b) ? std::abs(b) : 0.0); };
    const auto relative = [](double value, double scale) { return value > 0.0 ? value / std::max(scale, kTiny) : 0.0; };
    const double below = lo - v, above = v - hi;
    if (below > 0.0 || above > 0.0) {  // (scales only where needed: this runs after every solve)
      k.primal_infeasibility = std::max({k.primal_infeasibility, below, above});
      k.primal_relative = std::max({k.primal_relative, relative(below, row_scale(lo)), relative(above, row_scale(hi))});
    }
    if (y == 0.0) return;  // an inactive side adds no complementarity or dual sign residual
    const auto side = [&](double multiplier, double bound, double gap) {
      if (multiplier <= 0.0) return;
      const double weight = relative(multiplier * norm, dual_scale);
      if (std::isfinite(bound)) {
        k.complementarity = std::max(k.complementarity, multiplier * gap);
        k.complementarity_relative = std::max(k.complementarity_relative, std::min(weight, relative(gap, row_scale(bound))));
      } else {
        k.dual_sign_violation = std::max(k.dual_sign_violation, multiplier);
        k.dual_sign_relative = std::max(k.dual_sign_relative, weight);
      }
    };
    side(std::max(y, 0.0), lo, std::abs(v - lo));
    side(std::max(-y, 0.0), hi, std::abs(hi - v));
  }
};

}  // namespace

double KktResiduals::max_scaled() const {
  return std::max({stationarity_relative, primal_relative, complementarity_relative, dual_sign_relative});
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
  check_size("workspace.row_norm", workspace.row_norm.size(), m);
  workspace.Hx.noalias() = p.H * x;
  if (m > 0) {
    check_size("A rows", p.A.rows(), m);
    check_size("A cols", p.A.cols(), n);
    workspace.Aty.noalias() = p.A.transpose() * y_constraints;
    workspace.Ax.noalias() = p.A * x;
    workspace.row_norm = p.A.rowwise().norm();
  } else {
    workspace.Aty.setZero();
  }
  return kkt_residuals_from_products(p, x, y_bounds, y_constraints, workspace.Hx, workspace.Aty, workspace.Ax,
                                     workspace.row_norm);
}

KktResiduals kkt_residuals_from_products(const QpProblem& p, const Eigen::Ref<const Eigen::VectorXd>& x,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                                         const Eigen::Ref<const Eigen::VectorXd>& y_constraints,
                                         const Eigen::Ref<const Eigen::VectorXd>& Hx,
                                         const Eigen::Ref<const Eigen::VectorXd>& Aty,
                                         const Eigen::Ref<const Eigen::VectorXd>& Ax,
                                         const Eigen::Ref<const Eigen::VectorXd>& row_norm) {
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
  check_size("row_norm", row_norm.size(), m);
  KktResiduals k;
  // Stationarity: Hx + g − y_b − Aᵀy_c.
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    scale = std::max({scale, std::abs(Hx(i)), std::abs(p.g(i)), std::abs(y_bounds(i)), std::abs(Aty(i))});
    k.stationarity = std::max(k.stationarity, std::abs(Hx(i) + p.g(i) - y_bounds(i) - Aty(i)));
  }
  const double dual_scale = scale;
  k.stationarity_relative = k.stationarity > 0.0 ? k.stationarity / std::max(dual_scale, kTiny) : 0.0;
  const SideResiduals sides{k, 1.0 + x.lpNorm<Eigen::Infinity>(), dual_scale};
  for (Eigen::Index i = 0; i < n; ++i) sides.add(x(i), p.lb(i), p.ub(i), y_bounds(i), 1.0);
  for (Eigen::Index j = 0; j < m; ++j) sides.add(Ax(j), p.lbA(j), p.ubA(j), y_constraints(j), row_norm(j));
  return k;
}

KktResiduals kkt_residuals(const QpProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y_bounds,
                           const Eigen::Ref<const Eigen::VectorXd>& y_constraints) {
  KktWorkspace workspace(problem.g.size(), problem.lbA.size());
  return kkt_residuals(problem, x, y_bounds, y_constraints, workspace);
}

}  // namespace stride::solvers::qp
