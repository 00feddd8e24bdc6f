#include "solvers/qp/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

// Goldfarb & Idnani, "A numerically stable dual method for solving strictly convex quadratic
// programs", Math. Programming 27 (1983). Notation as there: constraints nᵀx ≥ b, active set
// normals N [n × q], J = L⁻ᵀQ with JᵀN = [R; 0], J = [J₁ J₂] split after column q, and for the
// constraint p being added, d = Jᵀn_p, z = J₂d₂ (primal step direction), r = R⁻¹d₁ (the
// negative of the dual step direction).

namespace stride::solvers::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kRedundant = 2;  // state_ of an equality implied by the active ones: never added
constexpr int kSkipped = 3;    // state_ of an inequality found dependent and satisfied: rechecked at the end

std::string dims(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "×" + std::to_string(cols);
}

// Columns i, j of M ← (c·M_i + s·M_j, −s·M_i + c·M_j): the Givens rotation that maps (a, b) to
// (√(a² + b²), 0) for c = a/√(a² + b²), s = b/√(a² + b²).
void rotate_columns(Eigen::MatrixXd& M, Eigen::Index i, Eigen::Index j, double c, double s) {
  for (Eigen::Index k = 0; k < M.rows(); ++k) {
    const double a = M(k, i), b = M(k, j);
    M(k, i) = c * a + s * b;
    M(k, j) = -s * a + c * b;
  }
}

}  // namespace

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::NotConvex: return "not convex";
    case QpStatus::IterationLimit: return "iteration limit";
    case QpStatus::InvalidInput: return "invalid input";
  }
  return "unknown";
}

DenseQpSolver::DenseQpSolver(int n, int m, QpSettings settings)
    : n_(n), m_(m), settings_(settings), llt_(std::max(n, 0)) {
  if (n < 1) throw std::invalid_argument("DenseQpSolver: n = " + std::to_string(n) + ", needs >= 1");
  if (m < 0) throw std::invalid_argument("DenseQpSolver: m = " + std::to_string(m) + ", needs >= 0");
  const auto check = [](const char* name, double value, double low, double high, bool low_open) {
    if (!(std::isfinite(value) && (low_open ? value > low : value >= low) && value < high))
      throw std::invalid_argument(std::string("QpSettings.") + name + " = " + std::to_string(value) +
                                  ", needs to be in " + (low_open ? "(" : "[") + std::to_string(low) + ", " +
                                  std::to_string(high) + ")");
  };
  if (settings.max_iterations < 1)
    throw std::invalid_argument("QpSettings.max_iterations = " + std::to_string(settings.max_iterations) +
                                ", needs >= 1");
  check("tolerance", settings.tolerance, 0.0, 1.0, true);
  check("dependency_tolerance", settings.dependency_tolerance, 0.0, 1.0, true);
  check("convexity_tolerance", settings.convexity_tolerance, 0.0, 1.0, false);
  check("symmetry_tolerance", settings.symmetry_tolerance, 0.0, kInf, false);

  J0_.resize(n, n);
  factored_H_.resize(n, n);
  J_.resize(n, n);
  R_.resize(n, n);
  At_.resize(n, m);
  x_unconstrained_.resize(n);
  x_.resize(n);
  d_.resize(n);
  z_.resize(n);
  r_.resize(n);
  u_.resize(n);
  row_norm_.resize(m);
  scratch_.resize(n);
  active_.resize(static_cast<std::size_t>(n));
  active_side_.resize(static_cast<std::size_t>(n));
  active_equality_.resize(static_cast<std::size_t>(n));
  state_.resize(static_cast<std::size_t>(n + m));
  warm_.resize(static_cast<std::size_t>(n + m));
  result_.x = Eigen::VectorXd::Zero(n);
  result_.y_bounds = Eigen::VectorXd::Zero(n);
  result_.y_constraints = Eigen::VectorXd::Zero(m);
  result_.working_set.bounds.assign(static_cast<std::size_t>(n), ActiveSide::Inactive);
  result_.working_set.constraints.assign(static_cast<std::size_t>(m), ActiveSide::Inactive);
  result_.message.reserve(256);
}

void DenseQpSolver::fail(QpStatus status, std::string message) {
  result_.status = status;
  result_.message = std::move(message);
}

bool DenseQpSolver::validate(const QpProblem& p, const WorkingSet* warm) {
  const auto size = [&](const char* name, Eigen::Index got, int expected, const char* dim) {
    if (got == expected) return true;
    fail(QpStatus::InvalidInput, std::string("QpProblem.") + name + " has size " + std::to_string(got) +
                                     ", expected " + dim + " = " + std::to_string(expected));
    return false;
  };
  if (p.H.rows() != n_ || p.H.cols() != n_) {
    fail(QpStatus::InvalidInput, "QpProblem.H is " + dims(p.H.rows(), p.H.cols()) + ", expected " + dims(n_, n_));
    return false;
  }
  if (!size("g", p.g.size(), n_, "n") || !size("lb", p.lb.size(), n_, "n") || !size("ub", p.ub.size(), n_, "n") ||
      !size("lbA", p.lbA.size(), m_, "m") || !size("ubA", p.ubA.size(), m_, "m"))
    return false;
  if (!(p.A.rows() == m_ && p.A.cols() == n_) && !(m_ == 0 && p.A.size() == 0)) {
    fail(QpStatus::InvalidInput, "QpProblem.A is " + dims(p.A.rows(), p.A.cols()) + ", expected " + dims(m_, n_));
    return false;
  }
  const auto finite = [&](const char* name, const Eigen::MatrixXd& M) {
    for (Eigen::Index j = 0; j < M.cols(); ++j)
      for (Eigen::Index i = 0; i < M.rows(); ++i)
        if (!std::isfinite(M(i, j))) {
          fail(QpStatus::InvalidInput, std::string("QpProblem.") + name + "(" + std::to_string(i) +
                                           (M.cols() > 1 ? ", " + std::to_string(j) : std::string()) + ") = " +
                                           std::to_string(M(i, j)) + ", needs to be finite");
          return false;
        }
    return true;
  };
  if (!finite("H", p.H) || !finite("g", p.g) || !finite("A", p.A)) return false;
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
  const auto bounds = [&](const char* lo_name, const char* hi_name, const Eigen::VectorXd& lo,
                          const Eigen::VectorXd& hi) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      std::string at = std::to_string(i);  // "[i]"; built in steps (GCC 12 -Wrestrict false positive)
      at.insert(at.begin(), '[');
      at.push_back(']');
      if (std::isnan(lo(i)) || std::isnan(hi(i))) {
        fail(QpStatus::InvalidInput, std::string("QpProblem.") + (std::isnan(lo(i)) ? lo_name : hi_name) + at + " is NaN");
        return false;
      }
      if (lo(i) > hi(i) || lo(i) == kInf || hi(i) == -kInf) {
        fail(QpStatus::InvalidInput, std::string("QpProblem.") + lo_name + at + " = " + std::to_string(lo(i)) +
                                         " and " + hi_name + at + " = " + std::to_string(hi(i)) +
                                         ": needs " + lo_name + " <= " + hi_name + ", " + lo_name + " < +inf, " +
                                         hi_name + " > -inf");
        return false;
      }
    }
    return true;
  };
  if (!bounds("lb", "ub", p.lb, p.ub) || !bounds("lbA", "ubA", p.lbA, p.ubA)) return false;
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

double DenseQpSolver::value(int c) const {
  return c < n_ ? x_(c) : At_.col(c - n_).dot(x_);
}

double DenseQpSolver::bound(int c, int side) const {
  if (c < n_) return side > 0 ? problem_->lb(c) : problem_->ub(c);
  return side > 0 ? problem_->lbA(c - n_) : problem_->ubA(c - n_);
}

double DenseQpSolver::normal_norm(int c) const { return c < n_ ? 1.0 : row_norm_(c - n_); }

double DenseQpSolver::violation_tolerance(int c, double b) const {
  return settings_.tolerance * (1.0 + std::abs(b) + normal_norm(c) * x_norm_);
}

double DenseQpSolver::dependent_tolerance(int c, double b) const {
  // n_c = Σ r_j n_j: the residual of c is Σ r_j (residual of j) + (Σ r_j b_j − b), so the
  // rounding in the active residuals enters weighted by |r_j|.
  double tolerance = violation_tolerance(c, b);
  for (int j = 0; j < q_; ++j) {
    const auto k = static_cast<std::size_t>(j);
    tolerance += std::abs(r_(j)) * violation_tolerance(active_[k], bound(active_[k], active_side_[k]));
  }
  return tolerance;
}

void DenseQpSolver::transformed_normal(int c, int side) {
  if (c < n_) {
    d_ = J_.row(c).transpose();  // Jᵀe_c: a row of J, no dense normal
  } else {
    d_.noalias() = J_.transpose() * At_.col(c - n_);
  }
  if (side < 0) d_ = -d_;
}

void DenseQpSolver::step_directions() {
  const int free = n_ - q_;
  if (free > 0)
    z_.noalias() = J_.rightCols(free) * d_.tail(free);
  else
    z_.setZero();
  auto r = r_.head(q_);
  r = d_.head(q_);
  R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);
}

bool DenseQpSolver::dependent() const {
  return d_.tail(n_ - q_).norm() <= settings_.dependency_tolerance * d_.norm();
}

void DenseQpSolver::add_active(int c, int side, bool equality, double multiplier) {
  // Rotate d₂ onto its first entry, bottom up; J follows, so that JᵀN = [R; 0] keeps holding.
  for (int j = n_ - 1; j > q_; --j) {
    const double a = d_(j - 1), b = d_(j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    rotate_columns(J_, j - 1, j, a / h, b / h);
    d_(j - 1) = h;
    d_(j) = 0.0;
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  const auto k = static_cast<std::size_t>(q_);
  active_[k] = c;
  active_side_[k] = side;
  active_equality_[k] = equality;
  u_(q_) = multiplier;
  state_[static_cast<std::size_t>(c)] = side;
  ++q_;
}

void DenseQpSolver::drop_active(int position) {
  state_[static_cast<std::size_t>(active_[static_cast<std::size_t>(position)])] = 0;
  for (int k = position; k + 1 < q_; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    const auto i = static_cast<std::size_t>(k);
    active_[i] = active_[i + 1];
    active_side_[i] = active_side_[i + 1];
    active_equality_[i] = active_equality_[i + 1];
    u_(k) = u_(k + 1);
  }
  --q_;
  // R is now upper Hessenberg from column `position` on: rotate its subdiagonal away.
  for (int j = position; j < q_; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b), c = a / h, s = b / h;
    for (int k = j; k < q_; ++k) {
      const double top = R_(j, k), bottom = R_(j + 1, k);
      R_(j, k) = c * top + s * bottom;
      R_(j + 1, k) = -s * top + c * bottom;
    }
    R_(j + 1, j) = 0.0;
    rotate_columns(J_, j, j + 1, c, s);
  }
}

void DenseQpSolver::restart() {
  x_ = x_unconstrained_;
  x_norm_ = x_.lpNorm<Eigen::Infinity>();
  J_ = J0_;
  q_ = 0;
  std::fill(state_.begin(), state_.end(), 0);
}

bool DenseQpSolver::is_equality(int c) const {
  return c < n_ ? problem_->lb(c) == problem_->ub(c) : problem_->lbA(c - n_) == problem_->ubA(c - n_);
}

// Adds constraint c at `side` as an equality from the current x, whatever the sign of the step
// (the minimiser over the enlarged active set, multipliers of any sign). d holds Jᵀn, z, r its
// directions.
void DenseQpSolver::add_as_equality(int c, int side, bool equality) {
  const double t = -slack(c, side) / d_.tail(n_ - q_).squaredNorm();
  x_ += t * z_;
  u_.head(q_) -= t * r_.head(q_);
  add_active(c, side, equality, t);
}

bool DenseQpSolver::add_equalities() {
  for (int c = 0; c < n_ + m_; ++c) {
    if (!is_equality(c)) continue;
    x_norm_ = x_.lpNorm<Eigen::Infinity>();
    transformed_normal(c, +1);
    step_directions();
    if (dependent()) {
      const double b = bound(c, +1);
      if (std::abs(slack(c, +1)) <= dependent_tolerance(c, b)) {
        state_[static_cast<std::size_t>(c)] = kRedundant;  // implied by the active equalities
        continue;
      }
      fail(QpStatus::Infeasible, name(c) + " = " + std::to_string(b) +
                                     " contradicts the other equalities (its normal is a combination of theirs)");
      return false;
    }
    add_as_equality(c, +1, true);
  }
  return true;
}

bool DenseQpSolver::add_warm_start() {
  for (int c = 0; c < n_ + m_; ++c) {
    const int side = warm_[static_cast<std::size_t>(c)];
    if (side == 0 || state_[static_cast<std::size_t>(c)] != 0) continue;
    transformed_normal(c, side);
    step_directions();
    if (dependent()) {
      warm_[static_cast<std::size_t>(c)] = 0;
      ++result_.warm_start_dropped;
      continue;
    }
    add_as_equality(c, side, false);
  }
  // Dual feasibility: an inequality with a negative multiplier is left out, and the set rebuilt.
  const double u_tolerance = settings_.tolerance * (1.0 + (q_ ? u_.head(q_).cwiseAbs().maxCoeff() : 0.0));
  bool all_signs_right = true;
  for (int j = 0; j < q_; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (active_equality_[k]) continue;
    if (u_(j) < -u_tolerance) {
      warm_[static_cast<std::size_t>(active_[k])] = 0;
      ++result_.warm_start_dropped;
      all_signs_right = false;
    } else {
      u_(j) = std::max(u_(j), 0.0);
    }
  }
  return all_signs_right;
}

std::string DenseQpSolver::name(int c) const {
  return c < n_ ? "bound x[" + std::to_string(c) + "]" : "constraint A[" + std::to_string(c - n_) + "] x";
}

const QpResult& DenseQpSolver::solve(const QpProblem& p, const WorkingSet* warm_start) {
  result_.iterations = 0;
  result_.warm_start_dropped = 0;
  result_.message.clear();
  problem_ = &p;
  q_ = 0;
  x_.setZero();
  std::fill(state_.begin(), state_.end(), 0);
  if (!validate(p, warm_start)) {
    result_.x.setZero();
    result_.y_bounds.setZero();
    result_.y_constraints.setZero();
    std::fill(result_.working_set.bounds.begin(), result_.working_set.bounds.end(), ActiveSide::Inactive);
    std::fill(result_.working_set.constraints.begin(), result_.working_set.constraints.end(), ActiveSide::Inactive);
    result_.objective = 0.0;
    result_.kkt = KktResiduals{};
    problem_ = nullptr;
    return result_;
  }

  // H = LLᵀ and J₀ = L⁻ᵀ, kept while H does not change (in MPC of an LTI model it never does:
  // an O(n²) comparison instead of an O(n³) factorisation per solve).
  if (!factored_ || p.H != factored_H_) {
    factored_ = false;
    llt_.compute(p.H);
    const double h_diagonal = p.H.diagonal().maxCoeff();
    if (llt_.info() != Eigen::Success ||
        llt_.matrixLLT().diagonal().cwiseAbs2().minCoeff() < settings_.convexity_tolerance * h_diagonal) {
      fail(QpStatus::NotConvex, "the Cholesky factorisation of H failed: H is not (numerically) positive definite");
      finish();
      return result_;
    }
    J0_.setIdentity();
    llt_.matrixU().solveInPlace(J0_);
    factored_H_ = p.H;
    factored_ = true;
  }
  x_unconstrained_ = llt_.solve(p.g);  // −H⁻¹g, the unconstrained minimiser
  x_unconstrained_ = -x_unconstrained_;
  if (m_ > 0 && (!transposed_ || p.A != At_.transpose())) {
    At_ = p.A.transpose();
    row_norm_ = At_.colwise().norm().transpose();
    transposed_ = true;
  }

  // Warm start: the sides a previous solve reported, where that side has a finite bound.
  std::fill(warm_.begin(), warm_.end(), 0);
  if (warm_start) {
    for (int c = 0; c < n_ + m_; ++c) {
      const ActiveSide s = c < n_ ? warm_start->bounds[static_cast<std::size_t>(c)]
                                  : warm_start->constraints[static_cast<std::size_t>(c - n_)];
      if (s == ActiveSide::Inactive || is_equality(c)) continue;  // equalities are always active
      const int side = s == ActiveSide::Lower ? +1 : s == ActiveSide::Upper ? -1 : 0;
      if (side == 0 || !std::isfinite(bound(c, side))) {
        ++result_.warm_start_dropped;
        continue;
      }
      warm_[static_cast<std::size_t>(c)] = side;
    }
  }
  for (;;) {
    restart();
    if (!add_equalities()) {
      finish();
      return result_;
    }
    if (!warm_start || add_warm_start()) break;
  }

  // The dual method: add the most violated constraint p, taking partial steps that drop the
  // active constraints whose multipliers reach zero first.
  int rechecks = 0;
  for (;;) {
    int p_index = -1, p_side = 0;
    double worst = 0.0;
    x_norm_ = x_.lpNorm<Eigen::Infinity>();
    for (int c = 0; c < n_ + m_; ++c) {
      if (state_[static_cast<std::size_t>(c)] != 0) continue;
      const double v = value(c), scale = std::max(normal_norm(c), 1e-300);
      const double lo = bound(c, +1), hi = bound(c, -1);
      if (lo - v > violation_tolerance(c, lo) && (lo - v) / scale > worst) {
        worst = (lo - v) / scale;
        p_index = c;
        p_side = +1;
      } else if (v - hi > violation_tolerance(c, hi) && (v - hi) / scale > worst) {
        worst = (v - hi) / scale;
        p_index = c;
        p_side = -1;
      }
    }
    if (p_index < 0) {
      // Primal feasible: optimal, unless a constraint skipped as dependent-and-satisfied (below)
      // is no longer that for the final active set; then it is reconsidered, a few times at most.
      bool skipped_violated = false;
      for (int c = 0; c < n_ + m_; ++c) {
        if (state_[static_cast<std::size_t>(c)] != kSkipped) continue;
        const double v = value(c), lo = bound(c, +1), hi = bound(c, -1);
        const int side = lo - v > violation_tolerance(c, lo) ? +1 : v - hi > violation_tolerance(c, hi) ? -1 : 0;
        if (side == 0) continue;
        transformed_normal(c, side);
        step_directions();
        if (dependent() && -slack(c, side) <= dependent_tolerance(c, bound(c, side))) continue;
        state_[static_cast<std::size_t>(c)] = 0;
        skipped_violated = true;
      }
      if (!skipped_violated) break;
      if (++rechecks > 3) {
        fail(QpStatus::Infeasible, "numerically dependent constraints could not all be satisfied");
        finish();
        return result_;
      }
      continue;
    }

    double u_new = 0.0;  // multiplier of p as it enters
    for (;;) {
      if (result_.iterations >= settings_.max_iterations) {
        fail(QpStatus::IterationLimit,
             "reached max_iterations = " + std::to_string(settings_.max_iterations) + " dual steps");
        finish();
        return result_;
      }
      ++result_.iterations;
      transformed_normal(p_index, p_side);
      step_directions();
      // Partial (dual) step: the largest t keeping the inequality multipliers u − t r ≥ 0.
      double t_dual = kInf;
      int drop = -1;
      const double r_tolerance = 1e-12 * (q_ ? r_.head(q_).cwiseAbs().maxCoeff() : 0.0);
      for (int j = 0; j < q_; ++j) {
        if (active_equality_[static_cast<std::size_t>(j)] || r_(j) <= r_tolerance) continue;
        if (const double t = u_(j) / r_(j); t < t_dual) {
          t_dual = t;
          drop = j;
        }
      }
      // Full (primal) step: the t making p active, if n_p is independent of the active normals.
      const bool no_primal_step = dependent();
      const double t_primal =
          no_primal_step ? kInf : std::max(0.0, -slack(p_index, p_side) / d_.tail(n_ - q_).squaredNorm());
      if (no_primal_step && drop < 0 && u_new == 0.0 &&
          -slack(p_index, p_side) <= dependent_tolerance(p_index, bound(p_index, p_side))) {
        // n_p = N r with its residual at the rounding level of the active constraints': satisfied
        // as far as can be told; left out for the rest of this solve (the KKT residuals show it).
        state_[static_cast<std::size_t>(p_index)] = kSkipped;
        --result_.iterations;
        break;
      }
      if (no_primal_step && drop < 0) {
        fail(QpStatus::Infeasible, name(p_index) + (p_side > 0 ? " >= " : " <= ") +
                                       std::to_string(bound(p_index, p_side)) +
                                       " cannot be satisfied together with the active constraints");
        finish();
        return result_;
      }
      const double t = std::min(t_dual, t_primal);
      if (!no_primal_step) x_ += t * z_;
      u_.head(q_) -= t * r_.head(q_);
      u_new += t;
      for (int j = 0; j < q_; ++j)
        if (!active_equality_[static_cast<std::size_t>(j)]) u_(j) = std::max(u_(j), 0.0);
      if (t_primal <= t_dual) {
        add_active(p_index, p_side, false, u_new);
        break;
      }
      u_(drop) = 0.0;
      drop_active(drop);
    }
  }
  result_.status = QpStatus::Solved;
  finish();
  return result_;
}

void DenseQpSolver::finish() {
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
  for (int c = 0; c < n_ + m_; ++c) {
    const int side = state_[static_cast<std::size_t>(c)];
    const ActiveSide s = is_equality(c) ? ActiveSide::Equality
                         : side == +1   ? ActiveSide::Lower
                         : side == -1   ? ActiveSide::Upper
                                        : ActiveSide::Inactive;
    if (c < n_)
      result_.working_set.bounds[static_cast<std::size_t>(c)] = s;
    else
      result_.working_set.constraints[static_cast<std::size_t>(c - n_)] = s;
  }
  scratch_.noalias() = p.H * x_;
  result_.objective = 0.5 * x_.dot(scratch_) + p.g.dot(x_);
  result_.kkt = kkt_residuals(p, result_.x, result_.y_bounds, result_.y_constraints, scratch_);
  problem_ = nullptr;
}

}  // namespace stride::solvers::qp
