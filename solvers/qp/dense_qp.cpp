#include <stride/solvers/qp/dense_qp.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>

#include <stride/solvers/bitwise_equal.hpp>
#include <stride/solvers/qp/dense_qp_detail.hpp>

// Goldfarb & Idnani, "A numerically stable dual method for solving strictly convex quadratic
// programs", Math. Programming 27 (1983), with constraints nᵀx ≥ b and, for the constraint p
// being added, the primal step direction z = H⁻¹(n_p − N r) and the (negated) dual step
// direction r, N r being the part of n_p the active normals N account for in the H⁻¹ metric.
//
// Here in range-space form, in the variables v = Lᵀx (H = LLᵀ) where the metric is Euclidean:
// with b = L⁻¹n_p and B = L⁻¹N, r is the least-squares solution of B r ≈ b, w = b − B r ⊥ B,
// z = L⁻ᵀw, and the primal step to make p active is t = −slack / ‖w‖² (G&I: d₂ = J₂ᵀn_p, ‖d₂‖ =
// ‖w‖). Only R with BᵀB = RᵀR is kept (no orthogonal factor): r comes from the seminormal
// equations RᵀR r = Bᵀb with iterative refinement, the corrected seminormal equations of
// Björck, "Stability analysis of the method of seminormal equations for linear least squares
// problems", Linear Algebra Appl. 88/89 (1987), as accurate as a QR solve while cond(B)² ε < 1.
// An add appends the column [R r; ‖w‖] to R; a drop deletes a column and rotates the rows
// (Givens) back to triangular form; no n × n matrix is updated (Rᵀ is kept beside R only
// because a column-major lower solve is ~3× faster than a transposed one).
//
// Warm start (and equalities): the whole set is factorised at once, by Cholesky of the cached
// inner products of its transformed normals while H and A repeat (O(q³/6) from a cache lookup
// per pair), else by one Householder QR (which also leaves out dependent normals); its
// multipliers and x come from RᵀR u = b' − Bᵀv₀, refined on the slacks at the first violation
// scan. Before: one add per warm-start constraint, O(q n²) each.
//
// This file: the solve loop, the warm start and polishing. The factorisation and its updates
// are in dense_qp_factorization.cpp, the input checks, infeasibility certificates and KKT
// residuals in dense_qp_checks.cpp.

namespace stride::solvers::qp {

using namespace detail;
using solvers::bitwise_equal;

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::Inaccurate: return "inaccurate";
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
  check("accuracy", settings.accuracy, 0.0, 1.0, true);
  check("symmetry_tolerance", settings.symmetry_tolerance, 0.0, kInf, false);

  const auto size = [](int k) { return static_cast<std::size_t>(k); };
  L_inverse_.resize(n, n);
  factored_H_.resize(n, n);
  cached_A_.resize(m, n);
  At_.resize(n, m);
  normals_.resize(n, n + m);
  normal_valid_.assign(size(n + m), 0);
  normal_norm_.resize(n + m);
  row_norm_.resize(m);
  v_unconstrained_.resize(n);
  x_unconstrained_.resize(n);
  x_.resize(n);
  Ax_.setZero(m);
  b_.resize(n);
  w_.resize(n);
  z_.resize(n);
  residual_.resize(n);
  polish_work_.resize(n);
  state_.assign(size(n + 2 * m), 0);
  equality_.assign(size(n + m), 0);
  block_norm_.resize(n + m);
  householder_work_.resize(n + m);
  candidate_.resize(size(n + m));
  candidate_side_.resize(size(n + m));
  candidate_equality_.resize(size(n + m));
  dependent_equalities_.resize(size(n + m));
  soft_row_.assign(size(m), 0);
  slack_free_.assign(size(m), 0);
  slack_position_.assign(size(m), -1);
  slack_.setZero(m);
  slack_beta_.setZero(m);
  kkt_workspace_ = KktWorkspace(n, m);
  if (n + m <= kGramCacheLimit) {
    gram_size_ = size(n + m) * size(n + m);
    gram_.reset(new double[gram_size_]);
    gram_epoch_.reset(static_cast<std::uint32_t*>(std::calloc(gram_size_, sizeof(std::uint32_t))));
    if (!gram_epoch_) throw std::bad_alloc();
  }
  reserve_active(n);
  result_.x = Eigen::VectorXd::Zero(n);
  result_.y_bounds = Eigen::VectorXd::Zero(n);
  result_.y_constraints = Eigen::VectorXd::Zero(m);
  result_.working_set.bounds.assign(size(n), ActiveSide::Inactive);
  result_.working_set.constraints.assign(size(m), ActiveSide::Inactive);
  result_.message.reserve(256);
}

void DenseQpSolver::touch_workspace() {
  // Through volatile bytes: the compiler keeps every read and write, and reading a byte whose
  // value was never set is defined for unsigned char.
  const auto touch = [](void* data, std::size_t bytes) {
    auto* b = static_cast<volatile unsigned char*>(data);
    constexpr std::size_t kPage = 4096;  // the smallest page size Linux uses
    for (std::size_t i = 0; i < bytes; i += kPage) b[i] = b[i];
    if (bytes > 0) b[bytes - 1] = b[bytes - 1];
  };
  const auto matrix = [&](Eigen::MatrixXd& M) { touch(M.data(), sizeof(double) * static_cast<std::size_t>(M.size())); };
  for (Eigen::MatrixXd* M : {&L_inverse_, &factored_H_, &cached_A_, &At_, &normals_, &B_, &R_, &Rt_, &block_}) matrix(*M);
  if (gram_size_ > 0) {
    touch(gram_.get(), sizeof(double) * gram_size_);
    touch(gram_epoch_.get(), sizeof(std::uint32_t) * gram_size_);
  }
}

void DenseQpSolver::reserve_active(int capacity) {
  const auto size = static_cast<std::size_t>(capacity);
  capacity_ = capacity;
  B_.resize(n_, capacity);
  R_.resize(capacity, capacity);   // only the leading triangle is read, always written first
  Rt_.resize(capacity, capacity);
  active_bound_.resize(capacity);
  r_.resize(capacity);
  d1_.resize(capacity);
  u_.resize(capacity);
  correction_.resize(capacity);
  slack_residual_.setZero(capacity);
  active_.resize(size);
  active_side_.resize(size);
  active_equality_.resize(size);
  active_slack_.assign(size, -1);
  block_.resize(capacity, n_ + m_);  // n dense rows + one per free slack among the candidates
}

void DenseQpSolver::fail(QpStatus status, std::string message) {
  result_.status = status;
  result_.message = std::move(message);
}

double DenseQpSolver::bound(int c, int side) const {
  if (c < n_) return side > 0 ? problem_->lb(c) : problem_->ub(c);
  if (c < n_ + m_) return side > 0 ? problem_->lbA(c - n_) : problem_->ubA(c - n_);
  return 0.0;  // s ≥ 0
}

double DenseQpSolver::slack(int c, int side) const {
  if (c < n_) return side * (x_(c) - bound(c, side));
  if (c < n_ + m_) {
    const int k = c - n_;
    return side * (At_.col(k).dot(x_) - bound(c, side)) + slack_(k);
  }
  return slack_(c - n_ - m_);
}

double DenseQpSolver::normal_norm(int c) const { return c >= n_ && c < n_ + m_ ? row_norm_(c - n_) : 1.0; }

void DenseQpSolver::add_normal(int c, double weight, Eigen::VectorXd& v) const {
  if (c < n_)
    v(c) += weight;
  else
    v.noalias() += weight * At_.col(c - n_);
}

double DenseQpSolver::violation_tolerance(int c, double b) const {
  // Relative to the row's own scale (a row of small coefficients is held as tightly as a scaled
  // copy of it would be), as the primal residual of kkt.hpp.
  return settings_.tolerance * (normal_norm(c) * (1.0 + x_norm_) + std::abs(b));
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

std::string DenseQpSolver::name(int c) const {
  if (c < n_) return "bound x[" + std::to_string(c) + "]";
  if (c < n_ + m_) return "constraint A[" + std::to_string(c - n_) + "] x";
  return "slack s[" + std::to_string(c - n_ - m_) + "] >= 0";
}

bool DenseQpSolver::restart_with_equalities_only() {
  for (int j = 0; j < q_; ++j) result_.warm_start_dropped += !active_equality_[static_cast<std::size_t>(j)];
  std::fill(state_.begin(), state_.end(), 0);
  std::fill(slack_free_.begin(), slack_free_.end(), 0);
  candidates_ = 0;
  for (int c = 0; c < n_ + m_; ++c)
    if (is_equality(c)) push_candidate(c, +1, true);
  return start();
}

bool DenseQpSolver::start() {
  Ax_current_ = false;
  verify_active_ = false;
  q_ = 0;
  released_active_ = 0;
  std::fill(slack_position_.begin(), slack_position_.end(), -1);
  // Candidates (validate() and the warm start listed them): the equalities, then the warm
  // start's inequalities.
  int count = candidates_;
  if (count == 0) {
    x_ = unconstrained_x();
    return true;
  }

  int dependent_count = 0;
  const int accepted = factor_by_gram(count) ? count : factor_by_householder(count, dependent_count);
  // The accepted candidates become the active set (B from the cached normals).
  for (int j = 0; j < accepted; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const int c = candidate_[k];
    B_.col(j).noalias() = static_cast<double>(candidate_side_[k]) * transformed_normal(c);
    set_active_bound(j, c, candidate_side_[k]);
    active_[k] = c;
    active_side_[k] = candidate_side_[k];
    active_equality_[k] = candidate_equality_[k];
    active_slack_[k] = c >= n_ && soft_row(c - n_) && slack_free_[static_cast<std::size_t>(c - n_)] ? c - n_ : -1;
    if (active_slack_[k] >= 0) {
      slack_position_[static_cast<std::size_t>(active_slack_[k])] = j;
      ++released_active_;
    }
    state_[static_cast<std::size_t>(c)] = candidate_side_[k];
  }
  q_ = accepted;
  solve_active_set();

  // An equality dependent on the ones before it is either implied by them or contradicts them
  // (judged at an x solved to rounding).
  if (dependent_count > 0) refine_until_accurate();
  for (int i = 0; i < dependent_count; ++i) {
    const int c = dependent_equalities_[static_cast<std::size_t>(i)];
    load_normal(c, +1);
    directions();
    const double b = bound(c, +1);
    if (std::abs(slack(c, +1)) <= dependent_tolerance(c, b)) {
      state_[static_cast<std::size_t>(c)] = kRedundant;
      continue;
    }
    // A contradiction among the equalities alone is certified; one that involves the warm
    // start's inequalities says nothing: the equalities are started again without them.
    if (std::any_of(active_equality_.begin(), active_equality_.begin() + q_, [](char e) { return !e; }))
      return restart_with_equalities_only();
    certify_infeasible(c, +1, "contradicts the other equalities (its normal is a combination of theirs)");
    return false;
  }

  // Dual feasibility of the start: an inequality with a negative multiplier is left out; a held
  // slack whose row's multiplier exceeds its penalty is released (its bound's multiplier
  // ρ − |y| would be negative). Then the set is solved again.
  for (;;) {
    const double force_tolerance = settings_.tolerance * max_active_force();
    bool changed = false;
    for (int j = q_ - 1; j >= 0; --j) {
      const auto k = static_cast<std::size_t>(j);
      if (active_equality_[k]) continue;
      const int c = active_[k];
      if (u_(j) * normal_norm(c) < -force_tolerance) {
        ++result_.warm_start_dropped;
        if (active_slack_[k] >= 0) slack_free_[static_cast<std::size_t>(active_slack_[k])] = 0;  // held again
        drop_active(j);
        changed = true;
      } else if (c >= n_ && soft_row(c - n_) && active_slack_[k] < 0 &&
                 (u_(j) - penalty(c - n_)) * normal_norm(c) > force_tolerance) {
        slack_free_[static_cast<std::size_t>(c - n_)] = 1;
        replace_active(j);
        changed = true;
      }
    }
    if (!changed) break;
    solve_active_set();
  }
  for (int j = 0; j < q_; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (active_equality_[k]) continue;
    u_(j) = std::max(u_(j), 0.0);
    const int c = active_[k];
    if (c >= n_ && soft_row(c - n_) && active_slack_[k] < 0) u_(j) = std::min(u_(j), penalty(c - n_));
  }
  return true;
}

const QpResult& DenseQpSolver::solve(const QpProblem& p, const WorkingSet* warm_start) {
  return solve_impl(p, warm_start, nullptr);
}

const QpResult& DenseQpSolver::solve_same_matrices(const QpProblem& p, const WorkingSet* warm_start) {
  return solve_impl(p, warm_start, nullptr, true);
}

const QpResult& DenseQpSolver::solve_impl(const QpProblem& p, const WorkingSet* warm_start, const Softening* soft,
                                          bool same_matrices) {
  result_.iterations = 0;
  result_.warm_start_dropped = 0;
  result_.certificate_margin = result_.certificate_residual = 0.0;
  result_.message.clear();
  polish_rounds_ = 0;
  kkt_evaluated_ = false;
  certificate_constraint_ = -1;
  problem_ = &p;
  soft_ = nullptr;
  Ax_current_ = false;
  q_ = 0;
  released_active_ = 0;
  x_.setZero();  // the result of an invalid or non-convex problem
  slack_.setZero();
  std::fill(state_.begin(), state_.end(), 0);  // (finish() reads it on every path)
  std::fill(slack_free_.begin(), slack_free_.end(), 0);
  soft_ = soft;
  if (soft) {
    for (int k = 0; k < m_; ++k) {
      const double rho = penalty(k);
      soft_row_[static_cast<std::size_t>(k)] = std::isfinite(rho);
      slack_beta_(k) = std::isfinite(rho) ? 1.0 / std::sqrt(soft->regularization * rho) : 0.0;
    }
  }
  if (!validate(p, warm_start, same_matrices)) {
    caches_valid_ = false;  // this problem's H and A may not be the cached ones
    soft_ = nullptr;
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
  if (!factorize(p)) {
    finish();
    return result_;
  }
  v_unconstrained_.noalias() = L_inverse_.triangularView<Eigen::Lower>() * p.g;
  v_unconstrained_ = -v_unconstrained_;  // v₀ = −L⁻¹g: the unconstrained minimiser in v
  x0_current_ = false;

  // Warm start: the sides a previous solve reported, where that side has a finite bound; the
  // candidates of start() after the equalities.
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
      push_candidate(c, side, false);
      // A soft row that was active with its slack free starts so (its slack is solved for).
      if (c >= n_ && soft_row(c - n_) && soft->released && (*soft->released)[static_cast<std::size_t>(c - n_)])
        slack_free_[static_cast<std::size_t>(c - n_)] = 1;
    }
  }
  if (!start()) {
    finish();
    return result_;
  }

  // The dual method: add the most violated constraint p, taking partial steps that drop the
  // active constraints whose multipliers reach zero first (and, for soft rows, release the slack
  // of a row whose multiplier reaches its penalty).
  int rechecks = 0;
  bool polished_before_certificate = false;
  const int constraints = soft ? n_ + 2 * m_ : n_ + m_;
  for (;;) {
    int p_index = -1, p_side = 0;
    double worst = 0.0;
    x_norm_ = x_.lpNorm<Eigen::Infinity>();
    if (soft && m_ > 0) x_norm_ = std::max(x_norm_, slack_.lpNorm<Eigen::Infinity>());
    if (m_ > 0) Ax_.noalias() = cached_A_ * x_;
    Ax_current_ = true;
    if (verify_active_) {
      // The start's active set was solved by the seminormal equations: its slacks at x (from the
      // product just made), refined until far below the violation tolerance.
      auto step = correction_.head(q_);
      bool accurate = true;
      for (int j = 0; j < q_; ++j) {
        const auto at = static_cast<std::size_t>(j);
        const int c = active_[at];
        const double value = c < n_ ? x_(c) : Ax_(c - n_) + (active_slack_[at] >= 0 ? active_side_[at] * slack_(c - n_) : 0.0);
        step(j) = active_bound_(j) - active_side_[at] * value;
        accurate = accurate && std::abs(step(j)) <= 1e-3 * violation_tolerance(c, active_bound_(j));
      }
      if (!accurate && refinements_ < kMaxRefinements) {
        ++refinements_;
        refine_active_set(step);
        for (int j = 0; j < q_; ++j) {
          const auto at = static_cast<std::size_t>(j);
          if (active_equality_[at]) continue;
          u_(j) = std::max(u_(j), 0.0);
          const int c = active_[at];
          if (c >= n_ && soft_row(c - n_) && active_slack_[at] < 0) u_(j) = std::min(u_(j), penalty(c - n_));
        }
        continue;
      }
      verify_active_ = false;
    }
    const auto consider = [&](int c, double violation, double b, int side) {
      if (violation <= 0.0 || violation <= violation_tolerance(c, b)) return;
      const double scaled = violation / std::max(normal_norm(c), 1e-300);
      if (scaled > worst) {
        worst = scaled;
        p_index = c;
        p_side = side;
      }
    };
    for (int c = 0; c < n_; ++c) {
      if (state_[static_cast<std::size_t>(c)] != 0) continue;
      const double lo = p.lb(c), hi = p.ub(c), v = x_(c);
      consider(c, lo - v, lo, +1);
      consider(c, v - hi, hi, -1);
    }
    for (int k = 0; k < m_; ++k) {
      const int c = n_ + k;
      if (state_[static_cast<std::size_t>(c)] != 0) continue;
      const double lo = p.lbA(k), hi = p.ubA(k), v = Ax_(k), s = slack_(k);
      consider(c, lo - v - s, lo, +1);
      consider(c, v - s - hi, hi, -1);
    }
    if (soft)
      for (int k = 0; k < m_; ++k) {
        const int c = n_ + m_ + k;
        if (!soft_row_[static_cast<std::size_t>(k)] || !slack_free_[static_cast<std::size_t>(k)] ||
            state_[static_cast<std::size_t>(c)] != 0)
          continue;
        consider(c, -slack_(k), 0.0, +1);
      }
    if (p_index < 0) {
      // Primal feasible: optimal, unless a constraint skipped as dependent-and-satisfied (below)
      // is no longer that for the final active set; then it is reconsidered, a few times at most.
      bool skipped_violated = false;
      for (int c = 0; c < constraints; ++c) {
        if (state_[static_cast<std::size_t>(c)] != kSkipped) continue;
        const double lo = bound(c, +1), hi = bound(c, -1);
        const int side = -slack(c, +1) > violation_tolerance(c, lo)                     ? +1
                         : c < n_ + m_ && -slack(c, -1) > violation_tolerance(c, hi) ? -1
                                                                                      : 0;
        if (side == 0) continue;
        load_normal(c, side);
        directions();
        if (dependent() && -slack(c, side) <= dependent_tolerance(c, bound(c, side))) continue;
        state_[static_cast<std::size_t>(c)] = 0;
        skipped_violated = true;
      }
      if (!skipped_violated) {
        // The final check: Solved only if the relative KKT residuals meet `accuracy`; else the
        // active set's KKT system is refined in x-space, and the constraints scanned again.
        // (A softened solve's residuals are SoftConstraintQpSolver's to judge.)
        if (soft) break;
        evaluate_kkt();
        if (result_.kkt.max_scaled() <= settings_.accuracy || !polish()) break;
        continue;
      }
      if (++rechecks > 3) {
        fail(QpStatus::Inaccurate, "numerically dependent constraints could not all be satisfied");
        finish();
        return result_;
      }
      continue;
    }

    const bool p_soft_row = p_index >= n_ && p_index < n_ + m_ && soft_row(p_index - n_);
    double u_new = 0.0;  // multiplier of p as it enters
    for (;;) {
      if (result_.iterations >= settings_.max_iterations) {
        fail(QpStatus::IterationLimit,
             "reached max_iterations = " + std::to_string(settings_.max_iterations) + " dual steps");
        finish();
        return result_;
      }
      ++result_.iterations;
      load_normal(p_index, p_side);
      directions();
      // Partial (dual) step: the largest t keeping the inequality multipliers u − t r ≥ 0 (and
      // the multipliers of held slack bounds, ρ − u, ≥ 0).
      enum class Blocking { None, Drop, Release, ReleaseCandidate } blocking = Blocking::None;
      double t_dual = kInf;
      int blocking_position = -1;
      // r_j compared as r_j ‖L⁻¹n_j‖, the length of its column's share of b: independent of
      // the rows' scales.
      double r_tolerance = 0.0;
      for (int j = 0; j < q_; ++j)
        r_tolerance = std::max(r_tolerance, std::abs(r_(j)) * normal_norm_(active_[static_cast<std::size_t>(j)]));
      r_tolerance *= 1e-12;
      for (int j = 0; j < q_; ++j) {
        const auto k = static_cast<std::size_t>(j);
        if (active_equality_[k]) continue;
        const double r_weight = normal_norm_(active_[k]);
        if (r_(j) * r_weight > r_tolerance) {
          if (const double t = u_(j) / r_(j); t < t_dual) {
            t_dual = t;
            blocking = Blocking::Drop;
            blocking_position = j;
          }
        } else if (soft && r_(j) * r_weight < -r_tolerance && active_slack_[k] < 0 && active_[k] >= n_ &&
                   soft_row(active_[k] - n_)) {
          if (const double t = std::max(0.0, (penalty(active_[k] - n_) - u_(j)) / -r_(j)); t < t_dual) {
            t_dual = t;
            blocking = Blocking::Release;
            blocking_position = j;
          }
        }
      }
      if (p_soft_row && !slack_free_[static_cast<std::size_t>(p_index - n_)]) {
        if (const double t = std::max(0.0, penalty(p_index - n_) - u_new); t < t_dual) {
          t_dual = t;
          blocking = Blocking::ReleaseCandidate;
        }
      }
      // Full (primal) step: the t making p active, if n_p is independent of the active normals.
      const bool no_primal_step = dependent();
      const double t_primal = no_primal_step ? kInf : std::max(0.0, -slack(p_index, p_side) / w_norm2_);
      if (no_primal_step && blocking == Blocking::None && u_new == 0.0 &&
          -slack(p_index, p_side) <= dependent_tolerance(p_index, bound(p_index, p_side))) {
        // n_p = N r with its residual at the rounding level of the active constraints': satisfied
        // as far as can be told; left out for the rest of this solve (the KKT residuals show it).
        state_[static_cast<std::size_t>(p_index)] = kSkipped;
        --result_.iterations;
        break;
      }
      if (no_primal_step && blocking == Blocking::None) {
        // Infeasible, if a certificate says so; first the active set's solution is refined once
        // (an inaccurate x can make a satisfiable constraint look violated).
        if (!polished_before_certificate) {
          polished_before_certificate = true;
          if (polish()) break;  // scan again from the refined point
        }
        certify_infeasible(p_index, p_side);
        finish();
        return result_;
      }
      const double t = std::min(t_dual, t_primal);
      if (!no_primal_step) take_step(t);
      u_.head(q_) -= t * r_.head(q_);
      u_new += t;
      for (int j = 0; j < q_; ++j) {
        const auto k = static_cast<std::size_t>(j);
        if (active_equality_[k]) continue;
        u_(j) = std::max(u_(j), 0.0);
        if (soft && active_slack_[k] < 0 && active_[k] >= n_ && soft_row(active_[k] - n_))
          u_(j) = std::min(u_(j), penalty(active_[k] - n_));
      }
      if (t_primal <= t_dual) {
        if (p_index >= n_ + m_) {
          // s_k reached 0: its bound becomes active again, held implicitly (its multiplier is
          // ρ − |y_k|); the row, if active, loses its slack coordinate.
          const int k = p_index - n_ - m_;
          slack_free_[static_cast<std::size_t>(k)] = 0;
          slack_(k) = 0.0;
          if (const int position = slack_position_[static_cast<std::size_t>(k)]; position >= 0) replace_active(position);
        } else {
          add_active(p_index, p_side, false, u_new);
        }
        break;
      }
      if (blocking == Blocking::Drop) {
        u_(blocking_position) = 0.0;
        drop_active(blocking_position);
      } else if (blocking == Blocking::Release) {
        const int k = active_[static_cast<std::size_t>(blocking_position)] - n_;
        u_(blocking_position) = penalty(k);
        slack_free_[static_cast<std::size_t>(k)] = 1;
        replace_active(blocking_position);
      } else {  // ReleaseCandidate
        const int k = p_index - n_;
        u_new = penalty(k);
        slack_free_[static_cast<std::size_t>(k)] = 1;
      }
    }
  }
  result_.status = QpStatus::Solved;
  finish();
  return result_;
}

double DenseQpSolver::max_active_force() const {
  double force = 0.0;
  for (int j = 0; j < q_; ++j) force = std::max(force, std::abs(u_(j)) * normal_norm(active_[static_cast<std::size_t>(j)]));
  return force;
}

bool DenseQpSolver::polish() {
  // Iterative refinement of the KKT system of the active set as equalities, with residuals in
  // x-space (where cancellation in x = L⁻ᵀ(v₀ + B u) cannot hide them): with the active normals
  // N (side-signed) and their bounds b',
  //   r_d = Hx + g − N u,  r_p = Nᵀx − b',   H δx − N δu = −r_d,  Nᵀδx = −r_p,
  // so, with e = L⁻¹r_d and B = L⁻¹N:  RᵀR δu = Bᵀe − r_p,  δx = −L⁻ᵀ(e − B δu). Each step
  // gains a factor of about cond(H) ε. Not for free slacks (their coordinates are not in x).
  if (released_active_ > 0 || polish_rounds_ >= kMaxPolishRounds) return false;
  ++polish_rounds_;
  kkt_evaluated_ = false;
  const QpProblem& p = *problem_;
  const auto refine = [&] {
    for (int pass = 0; pass < kPolishPasses; ++pass) {
      const int q = q_;
      auto primal = correction_.head(q);
      residual_.noalias() = p.H * x_;
      residual_ += p.g;
      for (int j = 0; j < q; ++j) {
        const auto at = static_cast<std::size_t>(j);
        add_normal(active_[at], -active_side_[at] * u_(j), residual_);
        primal(j) = slack(active_[at], active_side_[at]);  // (no free slacks here)
      }
      polish_work_.noalias() = L_inverse_.triangularView<Eigen::Lower>() * residual_;  // e
      if (q > 0) {
        primal = -primal;
        primal.noalias() += B_.leftCols(q).transpose() * polish_work_;
        Rt_.topLeftCorner(q, q).triangularView<Eigen::Lower>().solveInPlace(primal);
        R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(primal);
        u_.head(q) += primal;
        polish_work_.noalias() -= B_.leftCols(q) * primal;
      }
      z_.noalias() = L_inverse_.triangularView<Eigen::Lower>().transpose() * polish_work_;
      x_ -= z_;
      if (z_.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + x_.lpNorm<Eigen::Infinity>())) break;
    }
  };
  refine();
  // An inequality whose multiplier the refinement turned negative is not active at the
  // optimum: the most negative one is dropped, and the smaller set refined.
  for (int round = 0; round < kMaxPolishRounds; ++round) {
    const double force_tolerance = settings_.tolerance * max_active_force();
    int worst = -1;
    double most_negative = -force_tolerance;
    for (int j = 0; j < q_; ++j) {
      const int c = active_[static_cast<std::size_t>(j)];
      if (!active_equality_[static_cast<std::size_t>(j)] && u_(j) * normal_norm(c) < most_negative) {
        most_negative = u_(j) * normal_norm(c);
        worst = j;
      }
    }
    if (worst < 0) break;
    drop_active(worst);
    refine();
  }
  for (int j = 0; j < q_; ++j)
    if (!active_equality_[static_cast<std::size_t>(j)]) u_(j) = std::max(u_(j), 0.0);
  Ax_current_ = false;
  x_norm_ = x_.lpNorm<Eigen::Infinity>();
  return true;
}

}  // namespace stride::solvers::qp
