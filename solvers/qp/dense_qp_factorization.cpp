#include <stride/solvers/qp/dense_qp.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/Householder>

#include <stride/solvers/bitwise_equal.hpp>
#include <stride/solvers/qp/dense_qp_detail.hpp>

// The dense QP solver's factorisation (dense_qp.cpp has the method): H = LLᵀ and L⁻¹, the
// transformed normals B = L⁻¹N of the active set and R with BᵀR = RᵀR, updated column by
// column as constraints are added and dropped (Givens rotations), the step directions from the
// corrected seminormal equations, and the whole-set factorisations of a warm start (Cholesky of
// cached inner products, or Householder QR).

namespace stride::solvers::qp {

using namespace detail;
using solvers::bitwise_equal;

void DenseQpSolver::new_gram_epoch() {
  if (++epoch_ == 0) {  // wrapped around: forget every entry
    std::fill(gram_epoch_.get(), gram_epoch_.get() + gram_size_, 0u);
    epoch_ = 1;
  }
}

bool DenseQpSolver::prepare(const QpProblem& p) {
  // The same checks as a solve's, so that what is cached here is as validated as what a solve
  // caches (a solve skips the checks of an H or A equal to the cached one).
  if (validate_matrices(p)) return factorize(p);
  caches_valid_ = false;
  return false;
}

bool DenseQpSolver::factorize(const QpProblem& p) {
  // H = LLᵀ, kept while H does not change (in MPC of an LTI model it never does: an O(n²)
  // comparison instead of an O(n³) factorisation per solve); the transformed normals likewise.
  caches_valid_ = false;
  if (!same_H_) {
    factored_ = false;
    std::fill(normal_valid_.begin(), normal_valid_.end(), 0);
    new_gram_epoch();
    llt_.compute(p.H);
    const double h_diagonal = p.H.diagonal().maxCoeff();
    if (llt_.info() != Eigen::Success ||
        llt_.matrixLLT().diagonal().cwiseAbs2().minCoeff() < settings_.convexity_tolerance * h_diagonal) {
      fail(QpStatus::NotConvex, "the Cholesky factorisation of H failed: H is not (numerically) positive definite "
                                "(a pivot below convexity_tolerance · max H_ii: singular or indefinite)");
      return false;
    }
    // L⁻¹ explicitly (as G&I's J₀ = L⁻ᵀ): every product with it is then a triangular
    // matrix-vector product, several times faster than a triangular solve at these sizes.
    // Column by column, each below its diagonal only (L⁻¹ is lower triangular): vector solves
    // need no workspace, where Eigen's blocked matrix solve takes it from the heap for large n.
    L_inverse_.setIdentity();
    const Eigen::Index n = L_inverse_.rows();
    for (Eigen::Index j = 0; j < n; ++j)
      llt_.matrixLLT().bottomRightCorner(n - j, n - j).triangularView<Eigen::Lower>().solveInPlace(
          L_inverse_.col(j).tail(n - j));
    if (!L_inverse_.allFinite()) {
      fail(QpStatus::InvalidInput, "QpProblem.H's scale cannot be represented: the inverse of its Cholesky factor "
                                   "overflows double (largest |H_ij| = " + std::to_string(h_diagonal) +
                                   "); rescale the problem");
      return false;
    }
    factored_H_ = p.H;
    factored_ = true;
  }
  if (!same_A_) {
    cached_A_ = p.A;
    At_ = cached_A_.transpose();
    row_norm_ = cached_A_.rowwise().norm();
    A_cached_ = true;
    std::fill(normal_valid_.begin() + n_, normal_valid_.end(), 0);
    new_gram_epoch();
  }
  caches_valid_ = true;
  return true;
}

const Eigen::VectorXd& DenseQpSolver::unconstrained_x() {
  if (!x0_current_) {
    x_unconstrained_.noalias() = L_inverse_.triangularView<Eigen::Lower>().transpose() * v_unconstrained_;
    x0_current_ = true;
  }
  return x_unconstrained_;
}

Eigen::Ref<const Eigen::VectorXd> DenseQpSolver::transformed_normal(int c) {
  auto column = normals_.col(c);
  if (!normal_valid_[static_cast<std::size_t>(c)]) {
    if (c < n_)
      column = L_inverse_.col(c);
    else
      column.noalias() = L_inverse_.triangularView<Eigen::Lower>() * At_.col(c - n_);
    normal_norm_(c) = column.norm();
    normal_valid_[static_cast<std::size_t>(c)] = 1;
  }
  return column;
}

void DenseQpSolver::load_normal(int c, int side) {
  candidate_constraint_ = c;
  candidate_sign_ = side;
  candidate_slack_ = -1;
  candidate_extra_ = 0.0;
  double dense_norm = 0.0;
  if (c < n_ + m_) {
    b_.noalias() = static_cast<double>(side) * transformed_normal(c);
    dense_norm = normal_norm_(c);
    const int k = c - n_;
    if (k >= 0 && soft_row(k) && slack_free_[static_cast<std::size_t>(k)]) candidate_slack_ = k;
  } else {
    b_.setZero();
    candidate_slack_ = c - n_ - m_;
  }
  if (candidate_slack_ >= 0) candidate_extra_ = slack_beta_(candidate_slack_);
  candidate_norm_ = std::sqrt(dense_norm * dense_norm + candidate_extra_ * candidate_extra_);
}

void DenseQpSolver::directions() {
  const int q = q_;
  w_ = b_;
  candidate_shared_ = candidate_slack_ >= 0 ? slack_position_[static_cast<std::size_t>(candidate_slack_)] : -1;
  own_residual_ = candidate_shared_ < 0 ? candidate_extra_ : 0.0;
  if (q == 0) {
    w_norm2_ = w_.squaredNorm() + own_residual_ * own_residual_;
    return;
  }
  const bool slacks = released_active_ > 0;
  if (slacks)
    for (int j = 0; j < q; ++j)
      if (active_slack_[static_cast<std::size_t>(j)] >= 0) slack_residual_(j) = j == candidate_shared_ ? candidate_extra_ : 0.0;
  // Corrected seminormal equations: r += (RᵀR)⁻¹ Bᵀw, w −= B·that, starting from r = 0, w = b.
  auto r = r_.head(q);
  auto d1 = d1_.head(q);
  r.setZero();
  d1.setZero();
  const auto R = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  const auto Rt = Rt_.topLeftCorner(q, q).triangularView<Eigen::Lower>();
  const auto B = B_.leftCols(q);
  double B_frobenius2 = 0.0;  // ‖B‖_F², of the dense part
  for (int j = 0; j < q; ++j) {
    const double norm = normal_norm_(active_[static_cast<std::size_t>(j)]);
    B_frobenius2 += norm * norm;
  }
  // While H and A are those of the last solve, the cached inner products give Bᵀb (the first
  // pass) without a product.
  const bool cached_inner_products = gram_ && same_H_ && same_A_ && candidate_constraint_ < n_ + m_;
  for (int pass = 0; pass <= kMaxRefinements; ++pass) {
    auto step = correction_.head(q);
    if (pass == 0 && cached_inner_products) {
      for (int j = 0; j < q; ++j)
        step(j) = active_side_[static_cast<std::size_t>(j)] * candidate_sign_ *
                  gram(candidate_constraint_, active_[static_cast<std::size_t>(j)]);
    } else if (pass == 0 && candidate_constraint_ >= n_ + m_) {
      step.setZero();  // a slack bound: no dense part
    } else {
      step.noalias() = B.transpose() * w_;
    }
    if (slacks)
      for (int j = 0; j < q; ++j)
        if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0) step(j) += slack_beta_(k) * slack_residual_(j);
    Rt.solveInPlace(step);
    d1 += step;  // R r accumulates the R⁻ᵀB'ᵀw of each pass
    R.solveInPlace(step);
    r += step;
    // A refinement's correction of w, B δ, is at most ‖B‖_F ‖δ‖: below 1e-13 ‖w‖ it is rounding,
    // and the product is skipped (most refinements, in well-conditioned problems).
    if (pass == 0 || std::sqrt(B_frobenius2) * step.norm() > 1e-13 * w_.norm()) w_.noalias() -= B * step;
    if (slacks)
      for (int j = 0; j < q; ++j)
        if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0) slack_residual_(j) -= slack_beta_(k) * step(j);
    // The first refinement (pass 1) always; more while it still corrects beyond rounding (the
    // correction shrinks by about cond(B)² ε per pass).
    if (pass >= 1 && step.cwiseAbs().maxCoeff() <= 1e-8 * r.cwiseAbs().maxCoeff()) break;
  }
  if (q == n_ && !slacks) {
    w_.setZero();  // a vertex: nothing is left orthogonal to n independent normals
  }
  w_norm2_ = w_.squaredNorm() + own_residual_ * own_residual_;
  if (slacks)
    for (int j = 0; j < q; ++j)
      if (active_slack_[static_cast<std::size_t>(j)] >= 0) w_norm2_ += slack_residual_(j) * slack_residual_(j);
}

bool DenseQpSolver::dependent() const {
  return std::sqrt(w_norm2_) <= settings_.dependency_tolerance * candidate_norm_;
}

void DenseQpSolver::take_step(double t) {
  z_.noalias() = L_inverse_.triangularView<Eigen::Lower>().transpose() * w_;  // z = L⁻ᵀw
  x_ += t * z_;
  Ax_current_ = false;
  // A slack coordinate of v is √(ηρ) s: s moves by t · w_s / √(ηρ) = t · β w_s.
  if (released_active_ > 0)
    for (int j = 0; j < q_; ++j)
      if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0)
        slack_(k) += t * slack_beta_(k) * slack_residual_(j);
  if (candidate_slack_ >= 0 && candidate_shared_ < 0) slack_(candidate_slack_) += t * candidate_extra_ * own_residual_;
}

void DenseQpSolver::add_active(int c, int side, bool equality, double multiplier) {
  // [B b] = Q' [R d₁; 0 ‖w‖] with d₁ = R r (from directions()), since b = B r + w and w ⊥ B.
  const int q = q_;
  if (q > 0) {
    R_.col(q).head(q) = d1_.head(q);
    Rt_.row(q).head(q) = d1_.head(q).transpose();
  }
  R_(q, q) = Rt_(q, q) = std::sqrt(w_norm2_);
  B_.col(q) = b_;
  set_active_bound(q, c, side);
  const auto k = static_cast<std::size_t>(q);
  active_[k] = c;
  active_side_[k] = side;
  active_equality_[k] = equality;
  active_slack_[k] = c >= n_ && c < n_ + m_ ? candidate_slack_ : -1;
  if (active_slack_[k] >= 0) {
    slack_position_[static_cast<std::size_t>(active_slack_[k])] = q;
    ++released_active_;
  }
  u_(q) = multiplier;
  state_[static_cast<std::size_t>(c)] = side;
  ++q_;
}

void DenseQpSolver::set_active_bound(int position, int c, int side) { active_bound_(position) = side * bound(c, side); }

void DenseQpSolver::drop_active(int position) {
  const auto at = static_cast<std::size_t>(position);
  state_[static_cast<std::size_t>(active_[at])] = 0;
  if (active_slack_[at] >= 0) {
    slack_position_[static_cast<std::size_t>(active_slack_[at])] = -1;
    --released_active_;
  }
  for (int k = position; k + 1 < q_; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    B_.col(k) = B_.col(k + 1);
    active_bound_(k) = active_bound_(k + 1);
    const auto i = static_cast<std::size_t>(k);
    active_[i] = active_[i + 1];
    active_side_[i] = active_side_[i + 1];
    active_equality_[i] = active_equality_[i + 1];
    active_slack_[i] = active_slack_[i + 1];
    if (active_slack_[i] >= 0) slack_position_[static_cast<std::size_t>(active_slack_[i])] = k;
    u_(k) = u_(k + 1);
  }
  --q_;
  // R is now upper Hessenberg from column `position` on: rotate its subdiagonal away.
  for (int j = position; j < q_; ++j) {
    const Rotation g = givens(R_(j, j), R_(j + 1, j));
    if (R_(j + 1, j) == 0.0) continue;
    R_(j, j) = g.h;
    R_(j + 1, j) = 0.0;
    for (int k = j + 1; k < q_; ++k) {
      const double top = R_(j, k), bottom = R_(j + 1, k);
      R_(j, k) = g.c * top + g.s * bottom;
      R_(j + 1, k) = -g.s * top + g.c * bottom;
    }
  }
  R_.col(q_).head(q_ + 1).setZero();
  transpose_factor(position);
}

void DenseQpSolver::transpose_factor(int from) {
  for (int j = from; j < q_; ++j) Rt_.row(j).head(j + 1) = R_.col(j).head(j + 1).transpose();
}

void DenseQpSolver::replace_active(int position) {
  const auto at = static_cast<std::size_t>(position);
  const int c = active_[at], side = active_side_[at];
  const bool equality = active_equality_[at];
  const double multiplier = u_(position);
  drop_active(position);
  load_normal(c, side);
  directions();
  add_active(c, side, equality, multiplier);
}

void DenseQpSolver::solve_active_set() {
  // The minimiser with the active set as equalities, in v: v = v₀ + B u with Bᵀv = b', i.e.
  // RᵀR u = b' − Bᵀv₀ (the seminormal equations); x = L⁻ᵀv. Checked, and refined if need be, on
  // the slacks at x at the first violation scan (or by refine_until_accurate).
  for (int k = 0; k < m_; ++k) slack_(k) = 0.0;
  const int q = q_;
  verify_active_ = q > 0;
  refinements_ = 0;
  Ax_current_ = false;
  if (q == 0) {
    x_ = unconstrained_x();
    x_norm_ = x_.lpNorm<Eigen::Infinity>();
    return;
  }
  const double free_slack = soft_ ? -1.0 / soft_->regularization : 0.0;  // the minimiser of ρ(s + ½ηs²)
  auto u = u_.head(q);
  u.noalias() = -B_.leftCols(q).transpose() * v_unconstrained_;
  u += active_bound_.head(q);
  for (int j = 0; j < q; ++j)
    if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0) {
      u(j) -= free_slack;
      slack_(k) = free_slack;
    }
  Rt_.topLeftCorner(q, q).triangularView<Eigen::Lower>().solveInPlace(u);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(u);
  w_ = v_unconstrained_;
  w_.noalias() += B_.leftCols(q) * u;
  x_.noalias() = L_inverse_.triangularView<Eigen::Lower>().transpose() * w_;
  for (int j = 0; j < q; ++j)  // s = s₀ + β (β u): a free slack's coordinate of v is s / β
    if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0) slack_(k) += slack_beta_(k) * slack_beta_(k) * u(j);
  x_norm_ = x_.lpNorm<Eigen::Infinity>();
}

void DenseQpSolver::refine_active_set(Eigen::Ref<Eigen::VectorXd> step) {
  // Iterative refinement of the active set's solution: RᵀR δ = −(slacks), u += δ, x += L⁻ᵀBδ.
  const int q = q_;
  Rt_.topLeftCorner(q, q).triangularView<Eigen::Lower>().solveInPlace(step);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(step);
  u_.head(q) += step;
  w_.noalias() = B_.leftCols(q) * step;
  z_.noalias() = L_inverse_.triangularView<Eigen::Lower>().transpose() * w_;
  x_ += z_;
  Ax_current_ = false;
  for (int j = 0; j < q; ++j)
    if (const int k = active_slack_[static_cast<std::size_t>(j)]; k >= 0)
      slack_(k) += slack_beta_(k) * slack_beta_(k) * step(j);
  x_norm_ = x_.lpNorm<Eigen::Infinity>();
}

bool DenseQpSolver::refine_until_accurate() {
  auto step = correction_.head(q_);
  for (int pass = 0; pass <= kMaxRefinements; ++pass) {
    bool accurate = true;
    for (int j = 0; j < q_; ++j) {
      const auto k = static_cast<std::size_t>(j);
      step(j) = -slack(active_[k], active_side_[k]);
      accurate = accurate && std::abs(step(j)) <= 1e-3 * violation_tolerance(active_[k], active_side_[k] * active_bound_(j));
    }
    if (accurate) return true;
    if (pass == kMaxRefinements) break;
    refine_active_set(step);
  }
  return false;
}

double DenseQpSolver::compute_gram(int c, int d) {
  const auto size = static_cast<std::size_t>(n_ + m_);
  const auto at = static_cast<std::size_t>(c) * size + static_cast<std::size_t>(d);
  const auto mirror = static_cast<std::size_t>(d) * size + static_cast<std::size_t>(c);
  gram_[at] = gram_[mirror] = transformed_normal(c).dot(transformed_normal(d));
  gram_epoch_[at] = gram_epoch_[mirror] = epoch_;
  return gram_[at];
}

bool DenseQpSolver::factor_by_gram(int count) {
  // BᵀB = RᵀR by Cholesky, from the cached inner products of the transformed normals (plus the
  // slack coordinates of free slacks, each its own): O(q³/6) instead of a QR of B. Accepted only
  // if every pivot, the part of a column orthogonal to the ones before it, is at least
  // kGramPivot of the column (then the Gram matrix' squared condition costs no accuracy that
  // the refinement of the solves does not recover); otherwise the Householder QR decides.
  // Only while H and A are those of the last solve: otherwise every inner product is new, and
  // computing them costs as much as the QR that also decides dependence exactly.
  if (!gram_ || count > capacity_ || !same_H_ || !same_A_) return false;
  // The lower triangle of Rt_'s leading block: the signed inner products (row c_j of the cache,
  // read along increasing c_i).
  const auto size = static_cast<std::size_t>(n_ + m_);
  auto L = Rt_.topLeftCorner(count, count);
  for (int j = 0; j < count; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const int c = candidate_[k];
    const double side = candidate_side_[k];
    const std::size_t row = static_cast<std::size_t>(c) * size;
    auto column = L.col(j);
    for (int i = j; i < count; ++i) {
      const auto at = static_cast<std::size_t>(i);
      const int d = candidate_[at];
      const double value = gram_epoch_[row + static_cast<std::size_t>(d)] == epoch_ ? gram_[row + static_cast<std::size_t>(d)]
                                                                                  : compute_gram(c, d);
      column(i) = side * candidate_side_[at] * value;
    }
    if (c >= n_ && soft_row(c - n_) && slack_free_[static_cast<std::size_t>(c - n_)])
      column(j) += slack_beta_(c - n_) * slack_beta_(c - n_);
  }
  // Left-looking Cholesky LLᵀ in place, one GEMV per column: L(k+1:, k) = (G(k+1:, k) −
  // L(k+1:, :k) L(k, :k)ᵀ) / L(k, k). Each column of L is written to R = Lᵀ's row as well, so
  // that L(k, :k)ᵀ is R's column k, contiguous, when step k needs it.
  for (int k = 0; k < count; ++k) {
    const int below = count - k - 1;
    const double squared_norm = L(k, k);
    const auto row_k = R_.col(k).head(k);  // L(k, :k)ᵀ
    const double pivot = squared_norm - row_k.squaredNorm();
    if (!(pivot > kGramPivot * kGramPivot * squared_norm)) return false;
    const double diagonal = std::sqrt(pivot);
    L(k, k) = R_(k, k) = diagonal;
    if (below == 0) continue;
    auto column = L.col(k).tail(below);
    if (k > 0) column.noalias() -= L.bottomLeftCorner(below, k) * row_k;
    column /= diagonal;
    R_.row(k).segment(k + 1, below) = column.transpose();
  }
  return true;
}

int DenseQpSolver::factor_by_householder(int count, int& dependent_count) {
  // The candidates' transformed normals, one row more per free slack, into block_; Householder
  // QR column by column, leaving out a column whose part orthogonal to the columns before it is
  // numerically zero (the same test as dependent() for a one-by-one add).
  int rows = n_;
  for (int i = 0; i < count; ++i) {
    const int c = candidate_[static_cast<std::size_t>(i)];
    if (c >= n_ && soft_row(c - n_) && slack_free_[static_cast<std::size_t>(c - n_)]) ++rows;
  }
  if (rows > n_) block_.block(n_, 0, rows - n_, count).setZero();
  for (int i = 0, extra = n_; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    load_normal(candidate_[k], candidate_side_[k]);
    block_.col(i).head(n_) = b_;
    if (candidate_slack_ >= 0) block_(extra++, i) = candidate_extra_;
    block_norm_(i) = candidate_norm_;
  }
  int accepted = 0;
  while (accepted < count) {
    const int i = accepted, left = rows - accepted;
    auto column = block_.col(i);
    const double orthogonal = left > 0 ? column.segment(accepted, left).norm() : 0.0;
    if (orthogonal <= settings_.dependency_tolerance * block_norm_(i)) {
      const auto k = static_cast<std::size_t>(i);
      if (candidate_equality_[k]) {
        dependent_equalities_[static_cast<std::size_t>(dependent_count++)] = candidate_[k];
      } else {
        ++result_.warm_start_dropped;
      }
      for (int j = i; j + 1 < count; ++j) {
        const auto at = static_cast<std::size_t>(j);
        block_.col(j).head(rows) = block_.col(j + 1).head(rows);
        block_norm_(j) = block_norm_(j + 1);
        candidate_[at] = candidate_[at + 1];
        candidate_side_[at] = candidate_side_[at + 1];
        candidate_equality_[at] = candidate_equality_[at + 1];
      }
      --count;
      continue;
    }
    double tau = 0.0, beta = 0.0;
    column.segment(accepted, left).makeHouseholderInPlace(tau, beta);
    if (i + 1 < count)
      block_.block(accepted, i + 1, left, count - i - 1)
          .applyHouseholderOnTheLeft(column.segment(accepted + 1, left - 1), tau, householder_work_.data());
    R_.col(accepted).head(accepted) = column.head(accepted);
    R_(accepted, accepted) = beta;
    ++accepted;
  }
  for (int j = 0; j < accepted; ++j) Rt_.row(j).head(j + 1) = R_.col(j).head(j + 1).transpose();
  return accepted;
}

}  // namespace stride::solvers::qp
