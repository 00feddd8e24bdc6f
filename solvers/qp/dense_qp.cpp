#include <stride/solvers/qp/dense_qp.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <stdexcept>

#include <Eigen/Householder>

#include <stride/solvers/bitwise_equal.hpp>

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

namespace stride::solvers::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kRedundant = 2;  // state_ of an equality implied by the active ones: never added
constexpr int kSkipped = 3;    // state_ of an inequality found dependent and satisfied: rechecked at the end
constexpr int kMaxRefinements = 3;  // corrected seminormal steps after the first solve, at most
constexpr double kGramPivot = 1e-4;  // factor_by_gram: smallest accepted relative pivot
constexpr int kGramCacheLimit = 512; // n + m up to which the inner products are cached ((n + m)² doubles)
constexpr int kPolishPasses = 3;     // refinement steps of one polish() round, at most
constexpr int kMaxPolishRounds = 4;  // polish() rounds of one solve, at most

std::string dims(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "×" + std::to_string(cols);
}

using solvers::bitwise_equal;

// The Givens rotation (c, s) with c·a + s·b = h = √(a² + b²) and −s·a + c·b = 0.
struct Rotation {
  double c, s, h;
};
Rotation givens(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  if (scale == 0.0) return {1.0, 0.0, 0.0};
  const double h = scale > 1e-150 && scale < 1e150 ? std::sqrt(a * a + b * b) : std::hypot(a, b);
  return {a / h, b / h, h};
}

}  // namespace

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
    L_inverse_.setIdentity();
    llt_.matrixL().solveInPlace(L_inverse_);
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
