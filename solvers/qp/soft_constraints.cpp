#include <stride/solvers/qp/soft_constraints.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace stride::solvers::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string field(const char* name, double value) {
  return std::string("SoftConstraintSettings.") + name + " = " + std::to_string(value);
}

}  // namespace

SoftConstraintQpSolver::SoftConstraintQpSolver(int n, int m, SoftConstraintSettings settings)
    : settings_(settings), solver_(n, m, settings.qp) {
  if (!(std::isfinite(settings.penalty) && settings.penalty > 0.0))
    throw std::invalid_argument(field("penalty", settings.penalty) + ", needs to be finite and > 0");
  if (!(settings.regularization > 0.0 && settings.regularization < 1.0))
    throw std::invalid_argument(field("regularization", settings.regularization) + ", needs to be in (0, 1)");
  solver_.reserve_active(n + m);  // free slacks add dimensions: up to n + m active constraints
  penalty_ = Eigen::VectorXd::Constant(m, settings.penalty);
  scratch_.resize(n);
  row_values_.resize(m);
  result_.x = Eigen::VectorXd::Zero(n);
  result_.y_bounds = Eigen::VectorXd::Zero(n);
  result_.y_constraints = Eigen::VectorXd::Zero(m);
  result_.slack = Eigen::VectorXd::Zero(m);
  result_.slack_multipliers = Eigen::VectorXd::Zero(m);
  result_.violated_rows.reserve(static_cast<std::size_t>(m));
  result_.working_set.active.bounds.assign(static_cast<std::size_t>(n), ActiveSide::Inactive);
  result_.working_set.active.constraints.assign(static_cast<std::size_t>(m), ActiveSide::Inactive);
  result_.working_set.softened.assign(static_cast<std::size_t>(m), 0);
  result_.message.reserve(256);
}

void SoftConstraintQpSolver::set_penalties(const Eigen::VectorXd& penalties) {
  if (penalties.size() != m())
    throw std::invalid_argument("SoftConstraintQpSolver::set_penalties: " + std::to_string(penalties.size()) +
                                " penalties, expected m = " + std::to_string(m()));
  for (Eigen::Index k = 0; k < penalties.size(); ++k)
    if (!(penalties(k) > 0.0))  // +inf (hard) passes, NaN and <= 0 do not
      throw std::invalid_argument("SoftConstraintQpSolver::set_penalties: penalty[" + std::to_string(k) +
                                  "] = " + std::to_string(penalties(k)) + ", needs > 0 (+inf: a hard row)");
  penalty_ = penalties;
}

void SoftConstraintQpSolver::set_soft_rows(const std::vector<std::uint8_t>& soft) {
  if (soft.size() != static_cast<std::size_t>(m()))
    throw std::invalid_argument("SoftConstraintQpSolver::set_soft_rows: " + std::to_string(soft.size()) +
                                " flags, expected m = " + std::to_string(m()));
  for (int k = 0; k < m(); ++k) penalty_(k) = soft[static_cast<std::size_t>(k)] ? settings_.penalty : kInf;
}

const SoftQpResult& SoftConstraintQpSolver::solve(const QpProblem& problem, const SoftWorkingSet* warm_start) {
  if (warm_start && warm_start->softened.size() != static_cast<std::size_t>(m())) {
    result_.status = QpStatus::InvalidInput;
    result_.message = "soft warm start has " + std::to_string(warm_start->softened.size()) +
                      " softened flags, expected m = " + std::to_string(m());
    return result_;
  }
  return solve_impl(problem, warm_start ? &warm_start->active : nullptr, warm_start ? &warm_start->softened : nullptr);
}

const SoftQpResult& SoftConstraintQpSolver::solve(const QpProblem& problem, const WorkingSet* warm_start) {
  return solve_impl(problem, warm_start, nullptr);
}

const SoftQpResult& SoftConstraintQpSolver::solve_impl(const QpProblem& problem, const WorkingSet* active,
                                                       const std::vector<std::uint8_t>* softened) {
  const DenseQpSolver::Softening softening{&penalty_, settings_.regularization, softened};
  const QpResult& r = solver_.solve_impl(problem, active, &softening);
  const int m = this->m();
  const double eta = settings_.regularization;
  result_.status = r.status;
  result_.message = r.message;
  result_.x = r.x;
  result_.y_bounds = r.y_bounds;
  result_.y_constraints = r.y_constraints;
  result_.iterations = r.iterations;
  result_.working_set.active.bounds = r.working_set.bounds;
  result_.working_set.active.constraints = r.working_set.constraints;
  result_.violated_rows.clear();
  result_.softened = false;
  result_.max_violation = 0.0;
  result_.kkt_max_scaled = 0.0;
  if (r.status == QpStatus::InvalidInput) {
    result_.slack.setZero();
    result_.slack_multipliers.setZero();
    std::fill(result_.working_set.softened.begin(), result_.working_set.softened.end(), 0);
    result_.objective = 0.0;
    return result_;
  }
  double penalty_cost = 0.0;
  int worst = -1;
  for (int k = 0; k < m; ++k) {
    const auto at = static_cast<std::size_t>(k);
    const double rho = penalty_(k);
    if (!std::isfinite(rho)) {
      result_.slack(k) = result_.slack_multipliers(k) = 0.0;
      result_.working_set.softened[at] = 0;
      continue;
    }
    const bool free = solver_.slack_free_[at] != 0;
    const double s = free ? std::max(0.0, solver_.slack_(k)) : 0.0;
    result_.slack(k) = s;
    result_.slack_multipliers(k) = rho * (1.0 + eta * s) - std::abs(r.y_constraints(k));
    result_.working_set.softened[at] = free && r.working_set.constraints[at] != ActiveSide::Inactive;
    penalty_cost += rho * (s + 0.5 * eta * s * s);
    // Violated: beyond the rounding level of the row's residual.
    const double b = std::max(std::abs(problem.lbA(k)) < kInf ? std::abs(problem.lbA(k)) : 0.0,
                              std::abs(problem.ubA(k)) < kInf ? std::abs(problem.ubA(k)) : 0.0);
    if (s > settings_.qp.tolerance * (1.0 + b)) {
      result_.violated_rows.push_back(k);
      if (s > result_.max_violation) {
        result_.max_violation = s;
        worst = k;
      }
    }
  }
  result_.objective = r.objective + penalty_cost;
  result_.softened = !result_.violated_rows.empty();
  if (r.status == QpStatus::Solved && result_.softened) {
    char text[160];
    std::snprintf(text, sizeof text, "softened %d of %d rows; the largest violation is %.6g, of constraint A[%d] x",
                  static_cast<int>(result_.violated_rows.size()), m, result_.max_violation, worst);
    result_.message.assign(text);  // within the reserved capacity: no allocation
  }
  softened_kkt(problem);
  if (result_.status == QpStatus::Solved && result_.kkt_max_scaled > settings_.qp.accuracy) {
    char text[160];
    std::snprintf(text, sizeof text, "the final KKT check of the softened problem failed (relative residual %.3g, accuracy %.3g)",
                  result_.kkt_max_scaled, settings_.qp.accuracy);
    result_.status = QpStatus::Inaccurate;
    result_.message.assign(text);
  }
  return result_;
}

void SoftConstraintQpSolver::softened_kkt(const QpProblem& p) {
  // The KKT conditions of the softened problem in the variables (x, s): stationarity in x is the
  // hard problem's (the rows' multipliers enter the same way); in s_k: ρ(1 + η s) − |y_k| − μ_k = 0
  // with μ_k ≥ 0 the multiplier of s_k ≥ 0 (so μ_k is the residual, and the conditions left are
  // μ_k ≥ 0 and μ_k s_k = 0).
  const KktWorkspace& products = solver_.kkt_workspace_;
  const int n = this->n(), m = this->m();
  const double eta = settings_.regularization;
  double stationarity = 0.0, scale = 0.0, primal = 0.0, primal_scale = 0.0, complementarity = 0.0, sign = 0.0;
  for (int i = 0; i < n; ++i) {
    const double aty = products.Aty(i), hx = products.Hx(i);
    scale = std::max({scale, std::abs(hx), std::abs(p.g(i)), std::abs(result_.y_bounds(i)), std::abs(aty)});
    stationarity = std::max(stationarity, std::abs(hx + p.g(i) - result_.y_bounds(i) - aty));
  }
  const auto side = [&](double v, double lo, double hi, double y) {
    primal = std::max({primal, lo - v, v - hi});
    const double y_lower = std::max(y, 0.0), y_upper = std::max(-y, 0.0);
    if (std::isfinite(lo))
      complementarity = std::max(complementarity, y_lower * std::abs(v - lo));
    else
      sign = std::max(sign, y_lower);
    if (std::isfinite(hi))
      complementarity = std::max(complementarity, y_upper * std::abs(hi - v));
    else
      sign = std::max(sign, y_upper);
  };
  for (int i = 0; i < n; ++i) {
    side(result_.x(i), p.lb(i), p.ub(i), result_.y_bounds(i));
    primal_scale = std::max(primal_scale, std::abs(result_.x(i)));
  }
  double slack_sign = 0.0;  // max −μ_k / (1 + ρ_k)
  for (int k = 0; k < m; ++k) {
    const double v = products.Ax(k), s = result_.slack(k), y = result_.y_constraints(k);
    primal_scale = std::max({primal_scale, std::abs(v), s});
    if (!std::isfinite(penalty_(k))) {
      side(v, p.lbA(k), p.ubA(k), y);
      continue;
    }
    // lbA − s ≤ v (multiplier y⁺) and v ≤ ubA + s (multiplier y⁻), s ≥ 0 (multiplier μ).
    side(v + s, p.lbA(k), kInf, std::max(y, 0.0));
    side(v - s, -kInf, p.ubA(k), std::min(y, 0.0));
    primal = std::max(primal, -s);
    scale = std::max({scale, penalty_(k), penalty_(k) * eta * s});  // the slack's gradient and Hessian term
    const double mu = result_.slack_multipliers(k);
    complementarity = std::max(complementarity, std::max(mu, 0.0) * s);
    slack_sign = std::max(slack_sign, -mu / (1.0 + penalty_(k) * (1.0 + eta * s)));
  }
  const double stationarity_scale = 1.0 + scale, scale_primal = 1.0 + primal_scale;
  result_.kkt_max_scaled = std::max({stationarity / stationarity_scale, sign / stationarity_scale, slack_sign,
                                     primal / scale_primal, complementarity / (stationarity_scale * scale_primal)});
}

}  // namespace stride::solvers::qp
