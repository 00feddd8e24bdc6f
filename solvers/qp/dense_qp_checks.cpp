#include <stride/solvers/qp/dense_qp.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

#include <stride/solvers/bitwise_equal.hpp>
#include <stride/solvers/qp/dense_qp_detail.hpp>

// The dense QP solver's checks (dense_qp.cpp has the method): the problem's dimensions and
// values before a solve, the certificate of an infeasible QP, and the KKT residuals of the
// result (kkt.hpp) with which every solve finishes.

namespace stride::solvers::qp {

using namespace detail;
using solvers::bitwise_equal;

bool DenseQpSolver::validate_matrices(const QpProblem& p, bool same_matrices) {
  if (p.H.rows() != n_ || p.H.cols() != n_) {
    fail(QpStatus::InvalidInput, "QpProblem.H is " + dims(p.H.rows(), p.H.cols()) + ", expected " + dims(n_, n_));
    return false;
  }
  if (!(p.A.rows() == m_ && p.A.cols() == n_) && !(m_ == 0 && p.A.size() == 0)) {
    fail(QpStatus::InvalidInput, "QpProblem.A is " + dims(p.A.rows(), p.A.cols()) + ", expected " + dims(m_, n_));
    return false;
  }
  // An H or A equal to the cached one was validated when it was cached.
  if (same_matrices && caches_valid_) {
    assert(bitwise_equal(p.H, factored_H_) && (m_ == 0 || bitwise_equal(p.A, cached_A_)) &&
           "solve_same_matrices: H or A differs from the cached one");
    same_H_ = same_A_ = true;
    return true;
  }
  same_H_ = factored_ && bitwise_equal(p.H, factored_H_);
  same_A_ = m_ == 0 || (A_cached_ && bitwise_equal(p.A, cached_A_));
  if ((!same_H_ && !all_finite("H", p.H)) || (!same_A_ && !all_finite("A", p.A))) return false;
  if (!same_H_) {
    const double h_max = p.H.cwiseAbs().maxCoeff();
    for (int j = 0; j < n_; ++j)
      for (int i = j + 1; i < n_; ++i)
        if (std::abs(p.H(i, j) - p.H(j, i)) > settings_.symmetry_tolerance * h_max) {
          fail(QpStatus::InvalidInput, "QpProblem.H is not symmetric: H(" + std::to_string(i) + ", " +
                                           std::to_string(j) + ") = " + std::to_string(p.H(i, j)) + " but H(" +
                                           std::to_string(j) + ", " + std::to_string(i) + ") = " +
                                           std::to_string(p.H(j, i)));
          return false;
        }
  }
  return true;
}

bool DenseQpSolver::all_finite(const char* name, Eigen::Ref<const Eigen::MatrixXd> M) {
  if (M.allFinite()) return true;
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j))) {
        fail(QpStatus::InvalidInput, std::string("QpProblem.") + name + "(" + std::to_string(i) +
                                         (M.cols() > 1 ? ", " + std::to_string(j) : std::string()) + ") = " +
                                         std::to_string(M(i, j)) + ", needs to be finite");
        return false;
      }
  return true;
}

bool DenseQpSolver::validate(const QpProblem& p, const WorkingSet* warm, bool same_matrices) {
  const auto size = [&](const char* name, Eigen::Index got, int expected, const char* dim) {
    if (got == expected) return true;
    fail(QpStatus::InvalidInput, std::string("QpProblem.") + name + " has size " + std::to_string(got) +
                                     ", expected " + dim + " = " + std::to_string(expected));
    return false;
  };
  if (p.H.rows() != n_ || p.H.cols() != n_) return validate_matrices(p);  // names H
  if (!size("g", p.g.size(), n_, "n") || !size("lb", p.lb.size(), n_, "n") || !size("ub", p.ub.size(), n_, "n") ||
      !size("lbA", p.lbA.size(), m_, "m") || !size("ubA", p.ubA.size(), m_, "m"))
    return false;
  if (!validate_matrices(p, same_matrices) || !all_finite("g", p.g)) return false;
  // The bounds, and on the way which are equalities (the first candidates of start()).
  candidates_ = 0;
  const auto bounds = [&](const char* lo_name, const char* hi_name, const Eigen::VectorXd& lo,
                          const Eigen::VectorXd& hi, int offset) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      const bool nan = std::isnan(lo(i)) || std::isnan(hi(i));
      if (!nan && lo(i) <= hi(i) && lo(i) != kInf && hi(i) != -kInf) {
        const int c = offset + static_cast<int>(i);
        const bool equality = lo(i) == hi(i) && !(offset > 0 && soft_row(static_cast<int>(i)));
        equality_[static_cast<std::size_t>(c)] = equality;
        if (equality) push_candidate(c, +1, true);
        continue;
      }
      std::string at = std::to_string(i);  // "[i]"; built in steps (GCC 12 -Wrestrict false positive)
      at.insert(at.begin(), '[');
      at.push_back(']');
      if (nan) {
        fail(QpStatus::InvalidInput, std::string("QpProblem.") + (std::isnan(lo(i)) ? lo_name : hi_name) + at + " is NaN");
      } else {
        fail(QpStatus::InvalidInput, std::string("QpProblem.") + lo_name + at + " = " + std::to_string(lo(i)) +
                                         " and " + hi_name + at + " = " + std::to_string(hi(i)) +
                                         ": needs " + lo_name + " <= " + hi_name + ", " + lo_name + " < +inf, " +
                                         hi_name + " > -inf");
      }
      return false;
    }
    return true;
  };
  if (!bounds("lb", "ub", p.lb, p.ub, 0) || !bounds("lbA", "ubA", p.lbA, p.ubA, n_)) return false;
  if (warm) {
    if (warm->bounds.size() != static_cast<std::size_t>(n_) ||
        warm->constraints.size() != static_cast<std::size_t>(m_)) {
      fail(QpStatus::InvalidInput, "warm start has " + std::to_string(warm->bounds.size()) + " bounds and " +
                                       std::to_string(warm->constraints.size()) + " constraints, expected n = " +
                                       std::to_string(n_) + " and m = " + std::to_string(m_));
      return false;
    }
  }
  return true;
}

void DenseQpSolver::certify_infeasible(int c, int side, const char* conflict) {
  // The dual ray of the failed add: λ = 1 on side·n_c and λ_j = −r_j on the active normals
  // (n_c = N r, and no r_j > 0 on an inequality blocks): Σ λ n = 0 with λ ≥ 0 on inequalities,
  // so Σ λ (side·b) > 0 contradicts Σ λ (side·nᵀx) ≥ Σ λ (side·b) for any feasible x. It is
  // checked in x-space from the data: the margin beyond `tolerance` of its scale, the residual
  // Σ λ n (at the iterate's scale) below the margin. An equality candidate may be taken with
  // either sign.
  certificate_constraint_ = -1;
  const double x_scale = 1.0 + x_.lpNorm<Eigen::Infinity>();
  auto lambda = correction_.head(q_);
  double margin = 0.0, scale = 0.0, sign = 1.0;
  const bool certifiable = c < n_ + m_ && released_active_ == 0 && candidate_slack_ < 0;
  const auto evaluate = [&](double s) {
    residual_.setZero();
    margin = scale = 0.0;
    const auto add = [&](int d, int d_side, double weight) {
      if (weight == 0.0) return;
      add_normal(d, weight * d_side, residual_);
      const double b = bound(d, d_side);
      margin += weight * d_side * b;
      scale += std::abs(weight) * (normal_norm(d) * x_scale + std::abs(b));
    };
    add(c, side, s);
    for (int j = 0; j < q_; ++j) {
      const auto at = static_cast<std::size_t>(j);
      lambda(j) = active_equality_[at] ? -s * r_(j) : std::max(-s * r_(j), 0.0);
      add(active_[at], active_side_[at], lambda(j));
    }
  };
  if (certifiable) {
    evaluate(sign);
    if (margin <= 0.0 && is_equality(c)) evaluate(sign = -1.0);
  }
  const double misfit = residual_.lpNorm<1>() * x_scale;
  const bool verified = certifiable && margin > settings_.tolerance * scale && misfit < 0.5 * margin;
  char text[200];
  std::snprintf(text, sizeof text, " (certificate margin %.3g, residual %.3g, relative)", scale > 0 ? margin / scale : 0.0,
                scale > 0 ? residual_.lpNorm<Eigen::Infinity>() / scale : 0.0);
  const std::string what = name(c) + (is_equality(c) ? " = " : side > 0 ? " >= " : " <= ") + std::to_string(bound(c, side));
  if (verified) {
    certificate_constraint_ = c;
    certificate_side_ = static_cast<int>(sign) * side;
    result_.certificate_margin = margin / scale;
    result_.certificate_residual = residual_.lpNorm<Eigen::Infinity>() / scale;
    fail(QpStatus::Infeasible, what + " " + conflict + text);
  } else {
    fail(QpStatus::Inaccurate, what + " is violated, but no infeasibility certificate checks out" +
                                   (certifiable ? std::string(text) : std::string(" (free slacks)")) +
                                   ": the constraints are nearly infeasible or ill-conditioned");
  }
}

void DenseQpSolver::evaluate_kkt() {
  const QpProblem& p = *problem_;
  result_.x = x_;
  result_.y_bounds.setZero();
  result_.y_constraints.setZero();
  for (int j = 0; j < q_; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const int c = active_[k];
    const double y = active_side_[k] * u_(j);
    if (c < n_)
      result_.y_bounds(c) = y;
    else
      result_.y_constraints(c - n_) = y;
  }
  KktWorkspace& products = kkt_workspace_;
  if (caches_valid_) {
    // From the cached copies of H and A (bitwise equal, and in cache); Aᵀy over the active rows.
    products.Hx.noalias() = factored_H_ * x_;
    products.Aty.setZero();
    for (int j = 0; j < q_; ++j)
      if (const int c = active_[static_cast<std::size_t>(j)]; c >= n_)
        products.Aty += result_.y_constraints(c - n_) * At_.col(c - n_);
    if (m_ > 0) {
      if (Ax_current_)
        products.Ax = Ax_;  // the last violation scan's, at this x
      else
        products.Ax.noalias() = cached_A_ * x_;
    }
    result_.kkt = kkt_residuals_from_products(p, result_.x, result_.y_bounds, result_.y_constraints, products.Hx,
                                              products.Aty, products.Ax, row_norm_);
  } else {
    result_.kkt = kkt_residuals(p, result_.x, result_.y_bounds, result_.y_constraints, products);
  }
  result_.objective = 0.5 * x_.dot(products.Hx) + p.g.dot(x_);
  kkt_evaluated_ = true;
}

void DenseQpSolver::finish() {
  // A free slack of an active row is what makes the row active (exactly, not as accumulated).
  if (soft_)
    for (int j = 0; j < q_; ++j)
      if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0) {
        const int side = active_side_[static_cast<std::size_t>(j)];
        slack_(k) = side * (bound(n_ + k, side) - At_.col(k).dot(x_));
      }
  if (!kkt_evaluated_) evaluate_kkt();
  result_.refinements = polish_rounds_;
  const auto side_of = [&](int c) {
    const int side = state_[static_cast<std::size_t>(c)];
    return is_equality(c) ? ActiveSide::Equality
           : side == +1   ? ActiveSide::Lower
           : side == -1   ? ActiveSide::Upper
                          : ActiveSide::Inactive;
  };
  for (int i = 0; i < n_; ++i) result_.working_set.bounds[static_cast<std::size_t>(i)] = side_of(i);
  for (int k = 0; k < m_; ++k) result_.working_set.constraints[static_cast<std::size_t>(k)] = side_of(n_ + k);
  if (result_.status == QpStatus::Solved || result_.status == QpStatus::Inaccurate) {
    if (!result_.x.allFinite() || !std::isfinite(result_.objective)) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "the solution cannot be represented in double: the objective ½xᵀHx + gᵀx is %g (largest |x_i| = %g); "
                    "rescale the problem",
                    result_.objective, result_.x.cwiseAbs().maxCoeff());
      fail(QpStatus::InvalidInput, text);
    } else if (result_.status == QpStatus::Solved && !soft_ && result_.kkt.max_scaled() > settings_.accuracy) {
      const KktResiduals& k = result_.kkt;
      char text[240];
      std::snprintf(text, sizeof text,
                    "the final KKT check failed (relative residuals: stationarity %.3g, primal %.3g, complementarity %.3g, "
                    "dual sign %.3g; accuracy %.3g)",
                    k.stationarity_relative, k.primal_relative, k.complementarity_relative, k.dual_sign_relative,
                    settings_.accuracy);
      fail(QpStatus::Inaccurate, text);
    }
  }
  if (result_.status == QpStatus::Infeasible && certificate_constraint_ >= 0) {
    // The certificate replaces the multipliers (QpResult): y_c = side · λ_c.
    result_.y_bounds.setZero();
    result_.y_constraints.setZero();
    const auto put = [&](int c, double y) { (c < n_ ? result_.y_bounds(c) : result_.y_constraints(c - n_)) += y; };
    put(certificate_constraint_, certificate_side_);
    for (int j = 0; j < q_; ++j) {
      const auto at = static_cast<std::size_t>(j);
      put(active_[at], active_side_[at] * correction_(j));
    }
  }
  problem_ = nullptr;
}

}  // namespace stride::solvers::qp
