#include <stride/solvers/condensing/condenser.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <stride/solvers/bitwise_equal.hpp>

namespace stride::solvers {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

bool finite_side(double lower, double upper) {
  return std::isfinite(lower) || std::isfinite(upper);
}
}  // namespace

Condenser::Condenser(int horizon, int nx, int nu, int nh) : N_(horizon), nx_(nx), nu_(nu), nh_(nh) {
  if (horizon < 1 || nx < 1 || nu < 1 || nh < 0)
    throw std::invalid_argument(
        "Condenser: needs N >= 1, nx >= 1, nu >= 1, nh >= 0 (got N = " + std::to_string(horizon) +
        ", nx = " + std::to_string(nx) + ", nu = " + std::to_string(nu) +
        ", nh = " + std::to_string(nh) + ")");
  const int nU = N_ * nu_, nX = (N_ + 1) * nx_;
  M_.setZero(nX, nx_ + 1 + nU);
  P_.setZero(nX, nx_);
  PA_.setZero(nx_, nx_);
  F_.setZero(nu_, nx_);
  T_.setZero(nu_, nx_ + 1 + nU);
  z_.setZero(nX);
  H_.setZero(nU, nU);
  Gx0_.setZero(nU, nx_);
  g_.setZero(nU);
  lb_.setZero(nU);
  ub_.setZero(nU);
  u_fixed_.setZero(nU);
  U_.setZero(nU);
  stationarity_.setZero(nU);
  lambda_next_.setZero(nx_);
  // Layout lists and shift maps at their largest, so that a layout change does not allocate them.
  const std::size_t max_rows = static_cast<std::size_t>((N_ + 1) * (nx_ + nh_));
  for (auto* rows : {&rows_, &previous_rows_}) rows->reserve(max_rows);
  for (auto* list : {&free_, &fixed_, &previous_free_, &next_free_})
    list->reserve(static_cast<std::size_t>(nU));
  next_row_.reserve(max_rows);
  previous_free_index_.assign(static_cast<std::size_t>(nU), -1);
  previous_row_index_.assign(max_rows, -1);
  bank_A_.setZero(static_cast<Eigen::Index>(max_rows), nU);
  bank_Ax0_.setZero(static_cast<Eigen::Index>(max_rows), nx_);
  bank_valid_.assign(max_rows, 0);
  row_position_.assign(max_rows, -1);
  free_position_.assign(static_cast<std::size_t>(nU), -1);
  layouts_.reserve(kMaxLayouts);
  parked_.reserve(kMaxLayouts);
}

void Condenser::condense(const ocp::OcpQp& qp) {
  if (qp.horizon != N_ || qp.nx != nx_ || qp.nu != nu_ || qp.nh != nh_)
    throw std::invalid_argument("Condenser: the QP has other dimensions than the condenser");
  source_ = &qp;
  const int nU = N_ * nu_;
  previous_rows_ = rows_;  // the layout the previous solve's working set refers to
  previous_free_ = free_;

  // Which rows and which fixed controls; resized only when that changes.
  bool rows_changed = false, free_changed = false;
  std::size_t row = 0;
  const auto keep_row = [&](int stage, int index, bool path) {
    if (row >= rows_.size() || rows_[row].stage != stage || rows_[row].index != index ||
        rows_[row].path != path) {
      rows_.resize(row);
      rows_.push_back({stage, index, path});
      rows_changed = true;
    }
    ++row;
  };
  for (int k = 0; k <= N_; ++k) {
    const ocp::OcpQpStage& s = qp[k];
    if (k > 0)
      for (int i = 0; i < nx_; ++i)
        if (finite_side(s.lbx(i), s.ubx(i))) keep_row(k, i, false);
    if (k < N_)
      for (int i = 0; i < nh_; ++i)
        if (finite_side(s.lg(i), s.ug(i))) keep_row(k, i, true);
  }
  if (row != rows_.size()) rows_.resize(row), rows_changed = true;
  std::size_t free_count = 0, n_fixed = 0;
  for (int k = 0; k < N_; ++k)
    for (int i = 0; i < nu_; ++i) {
      const int c = k * nu_ + i;
      lb_(c) = qp[k].lbu(i);
      ub_(c) = qp[k].ubu(i);
      const bool fixed = std::isfinite(lb_(c)) && lb_(c) == ub_(c);
      std::vector<int>& list = fixed ? fixed_ : free_;
      std::size_t& count = fixed ? n_fixed : free_count;
      if (count >= list.size() || list[count] != c) {
        list.resize(count);
        list.push_back(c);
        free_changed = true;
      }
      ++count;
    }
  if (free_count != free_.size() || n_fixed != fixed_.size()) {
    free_.resize(free_count), fixed_.resize(n_fixed);
    free_changed = true;
  }
  if (free_.empty())
    throw std::invalid_argument("Condenser: every control is fixed by equal bounds");
  const int m = n_rows(), nf = n_free();
  // The storage whose size follows the layout: one set per layout, swapped in (no allocation
  // once each layout was seen); every entry is written below, so it is only sized here.
  const int previous_layout = layout_id_;
  if (rows_changed || free_changed || layout_id_ < 0) identify_layout();
  if (layout_id_ != previous_layout) {
    swap_layout_storage(previous_layout);
    swap_layout_storage(layout_id_);
    rows_changed = true;  // the swapped-in rows are of that layout's last condense
  }
  const auto size = [](auto& matrix, int rows, int cols) {
    if (matrix.rows() != rows || matrix.cols() != cols) matrix.resize(rows, cols);
  };
  size(A_, m, nU);
  size(Ax0_, m, nx_);
  size(lbA_, m, 1);
  size(ubA_, m, 1);
  size(Grx0_, nf, nx_);
  size(gr_, nf, 1);
  size(lbAr_, m, 1);
  size(ubAr_, m, 1);
  size(reduced_.H, nf, nf);
  size(reduced_.g, nf, 1);
  size(reduced_.A, m, nf);
  size(reduced_.lb, nf, 1);
  size(reduced_.ub, nf, 1);
  size(reduced_.lbA, m, 1);
  size(reduced_.ubA, m, 1);
  build_shift_maps();

  // The state predictions depend only on A, B; H also on Q, S, R; a row also on its C, D row
  // and on which rows there are; which controls are fixed matters only for the reduction below.
  // When none of them changed (an LTI model with a quadratic cost: the linear special case; a
  // gait schedule that only moves which step displacements are free), only vectors are
  // recomputed. A linear time-varying cost or constraint (chapter 3's predefined CoM height)
  // keeps the predictions and the rows whose C, D rows did not change.
  const bool same_forward = matrices_valid_ && same_matrices(qp, saved_, MatrixGroup::Dynamics);
  const bool same_cost = same_forward && hessian_of_saved_ && same_matrices(qp, saved_, MatrixGroup::Cost);
  const bool same_constraints = same_forward && !changed_rows(qp, saved_, false);
  if (same_cost && same_constraints && !rows_changed) {
    condense_vectors(qp);
    condense_row_vectors(qp);
    reused_ = true;
  } else if (same_forward && layout_id_ >= 0 && snapshot_matches(qp)) {
    // This layout met these very matrices at its last condense (a periodic LTV problem: the gait
    // repeats its stages, and a predefined CoM height with them): its H and rows as they were.
    // Only with A, B those of saved_: the predictions M_ (read by add_state_least_squares and
    // the prediction accessors) are saved_'s.
    const Snapshot& s = snapshots_[static_cast<std::size_t>(layout_id_)];
    H_ = s.H;
    Gx0_ = s.Gx0;
    hessian_of_saved_ = borrows_saved(s);  // else H_ no longer belongs to saved_
    condense_vectors(qp);
    condense_row_vectors(qp);
    reused_ = true;
  } else {
    if (same_cost)
      condense_vectors(qp);
    else
      condense_matrices(qp, !same_forward);
    if (!same_forward)
      std::fill(bank_valid_.begin(), bank_valid_.end(), 0);
    else if (!same_constraints)
      changed_rows(qp, saved_, true);
    condense_rows(qp);
    reused_ = false;
    if (!same_cost || !same_constraints) save_matrices(qp, !same_cost);
    hessian_of_saved_ = true;
    take_snapshot();
  }

  // Fixed-variable elimination: U = E z + u_fixed (column by column: the matrices are
  // column-major).
  u_fixed_.setZero();
  stationarity_.setZero();  // H u_fixed
  lbAr_ = lbA_;
  ubAr_ = ubA_;
  for (int f : fixed_) {
    const double value = u_fixed_(f) = lb_(f);
    if (value == 0.0) continue;
    stationarity_.noalias() += value * H_.col(f);
    lbAr_.noalias() -= value * A_.col(f);
    ubAr_.noalias() -= value * A_.col(f);
  }
  for (int b = 0; b < nf; ++b) {
    const int cb = free_[static_cast<std::size_t>(b)];
    const auto column = H_.col(cb);
    auto reduced = reduced_.H.col(b);
    for (int a = 0; a < nf; ++a) reduced(a) = column(free_[static_cast<std::size_t>(a)]);
    gr_(b) = g_(cb) + stationarity_(cb);
    Grx0_.row(b) = Gx0_.row(cb);
    reduced_.lb(b) = lb_(cb);
    reduced_.ub(b) = ub_(cb);
    reduced_.A.col(b) = A_.col(cb);
  }
}

void Condenser::condense_matrices(const ocp::OcpQp& qp, bool forward) {
  // Forward: M_k = [Φ_k γ_k G_{k,0} … G_{k,k−1}], the sensitivity of Δx_k to (Δx_0, 1,
  // Δu_0..Δu_{k−1}):
  //   M_{k+1}[:, 0:c_k] = A_k M_k,   γ_{k+1} += b_k,   G_{k+1,k} = B_k   (c_k = nx + 1 + k·nu).
  // With A, B unchanged only the column γ (see condense_vectors).
  const int p = nx_ + 1;  // the columns Φ, γ
  const auto width = [&](int k) { return p + k * nu_; };
  if (forward) {
    M_.topRows(nx_).setZero();
    M_.topLeftCorner(nx_, nx_).setIdentity();
    for (int k = 0; k < N_; ++k) {
      const ocp::OcpQpStage& s = qp[k];
      const int r = k * nx_, rn = (k + 1) * nx_, c = width(k);
      M_.block(rn, 0, nx_, c).noalias() = s.A * M_.block(r, 0, nx_, c);
      M_.block(rn, nx_, nx_, 1) += s.b;
      M_.block(rn, c, nx_, nu_) = s.B;
    }
  } else {
    predict_offsets(qp);
  }

  // Backward: the cost-to-go Hessians of the free response, P_N = Q_N, P_k = Q_k + A_kᵀ P_{k+1} A_k
  // (P_k = Σ_{j≥k} Φ(j,k)ᵀ Q_j Φ(j,k), Φ(j,k) = A_{j−1} ⋯ A_k): since G_{j,i} = Φ(j,i+1) G_{i+1,i}
  // for j > i, Σ_{j>i} G_{j,i}ᵀ Q_j G_{j,l} = B_iᵀ P_{i+1} G_{i+1,l} (l ≤ i) — O(N nx³) here
  // instead of the O(N² nx² nu) of a recursion over every block column.
  P_.bottomRows(nx_) = qp[N_].Q;
  for (int k = N_ - 1; k >= 1; --k) {
    PA_.noalias() = P_.middleRows((k + 1) * nx_, nx_) * qp[k].A;
    auto P = P_.middleRows(k * nx_, nx_);
    P = qp[k].Q;
    P.noalias() += qp[k].A.transpose() * PA_;
  }

  // Control block i: T_i = F_i M_{i+1} + S_i M_i with F_i = B_iᵀ P_{i+1}, on the columns
  // [Φ, γ, G_{·,0..i}]: its Φ columns are ∂g_i/∂Δx_0 = S_i Φ_i + F_i Φ_{i+1}, its G columns
  //   H_{il} = F_i G_{i+1,l} + [l < i] S_i G_{i,l} + [l = i] R_i   (G_{i+1,i} = B_i);
  // the gradient g_i from condense_gradient (T's γ column is not the gradient's).
  for (int i = 0; i < N_; ++i) {
    const ocp::OcpQpStage& s = qp[i];
    const int rn = (i + 1) * nx_;
    F_.noalias() = s.B.transpose() * P_.middleRows(rn, nx_);
    auto T = T_.leftCols(width(i + 1));
    T.noalias() = F_ * M_.block(rn, 0, nx_, width(i + 1));
    T.leftCols(width(i)).noalias() += s.S * M_.block(i * nx_, 0, nx_, width(i));
    Gx0_.middleRows(i * nu_, nu_) = T.leftCols(nx_);
    H_.block(i * nu_, 0, nu_, (i + 1) * nu_) = T.rightCols((i + 1) * nu_);
    H_.block(i * nu_, i * nu_, nu_, nu_) += s.R;
  }
  condense_gradient(qp);
  H_.triangularView<Eigen::StrictlyUpper>() = H_.transpose();
}

void Condenser::condense_rows(const ocp::OcpQp& qp) {
  // Rows: state bounds read M_k's rows, path constraints C_k M_k + D_k on Δu_k; a row computed
  // since A, B, C, D last changed is copied from the bank.
  const int m = n_rows(), p = nx_ + 1;
  const auto width = [&](int k) { return p + k * nu_; };
  for (int c = 0; c < m; ++c) {
    const Row& rw = rows_[static_cast<std::size_t>(c)];
    const std::size_t key = row_key(rw);
    const auto bank_row = static_cast<Eigen::Index>(key);
    if (!bank_valid_[key]) {
      const int k = rw.stage, r = k * nx_;
      auto A = bank_A_.row(bank_row);
      A.setZero();
      if (!rw.path) {
        const auto row = M_.row(r + rw.index);
        A.head(k * nu_) = row.segment(p, k * nu_);
        bank_Ax0_.row(bank_row) = row.head(nx_);
      } else {
        const ocp::OcpQpStage& s = qp[k];
        auto row = T_.row(0).head(width(k));
        row.noalias() = s.C.row(rw.index) * M_.block(r, 0, nx_, width(k));
        A.head(k * nu_) = row.segment(p, k * nu_);
        A.segment(k * nu_, nu_) = s.D.row(rw.index);
        bank_Ax0_.row(bank_row) = row.head(nx_);
      }
      bank_valid_[key] = 1;
    }
    A_.row(c) = bank_A_.row(bank_row);
    Ax0_.row(c) = bank_Ax0_.row(bank_row);
  }
  condense_row_vectors(qp);
}

void Condenser::predict_offsets(const ocp::OcpQp& qp) {
  M_.block(0, nx_, nx_, 1).setZero();
  for (int k = 0; k < N_; ++k) {
    const int r = k * nx_, rn = (k + 1) * nx_;
    M_.block(rn, nx_, nx_, 1).noalias() = qp[k].A * M_.block(r, nx_, nx_, 1);
    M_.block(rn, nx_, nx_, 1) += qp[k].b;
  }
}

void Condenser::condense_vectors(const ocp::OcpQp& qp) {
  predict_offsets(qp);
  condense_gradient(qp);
}

void Condenser::condense_gradient(const ocp::OcpQp& qp) {
  // The gradient at U = 0, Δx_0 = 0: g_i = r_i + S_i γ_i + B_iᵀ z_{i+1}, with z_k = Σ_{j≥k}
  // Φ(j,k)ᵀ (Q_j γ_j + q_j) the cost-to-go gradient of the free response: z_N = Q_N γ_N + q_N,
  // z_k = Q_k γ_k + q_k + A_kᵀ z_{k+1}.
  const auto gamma = [&](int k) { return M_.block(k * nx_, nx_, nx_, 1).col(0); };
  z_.tail(nx_) = qp[N_].q;
  z_.tail(nx_).noalias() += qp[N_].Q * gamma(N_);
  for (int k = N_ - 1; k >= 1; --k) {
    auto z = z_.segment(k * nx_, nx_);
    z = qp[k].q;
    z.noalias() += qp[k].Q * gamma(k);
    z.noalias() += qp[k].A.transpose() * z_.segment((k + 1) * nx_, nx_);
  }
  for (int i = 0; i < N_; ++i) {
    auto gi = g_.segment(i * nu_, nu_);
    gi = qp[i].r;
    gi.noalias() += qp[i].S * gamma(i);
    gi.noalias() += qp[i].B.transpose() * z_.segment((i + 1) * nx_, nx_);
  }
}

void Condenser::condense_row_vectors(const ocp::OcpQp& qp) {
  // The rows' bounds, shifted by the predicted offsets γ; see condense_rows.
  const int m = n_rows();
  for (int c = 0; c < m; ++c) {
    const Row& rw = rows_[static_cast<std::size_t>(c)];
    const int r = rw.stage * nx_;
    const ocp::OcpQpStage& s = qp[rw.stage];
    if (!rw.path) {
      lbA_(c) = s.lbx(rw.index) - M_(r + rw.index, nx_);
      ubA_(c) = s.ubx(rw.index) - M_(r + rw.index, nx_);
    } else {
      const double shift = s.C.row(rw.index).dot(M_.block(r, nx_, nx_, 1).col(0));
      lbA_(c) = s.lg(rw.index) - shift;
      ubA_(c) = s.ug(rw.index) - shift;
    }
  }
}

bool Condenser::same_matrices(const ocp::OcpQp& qp, const ocp::OcpQp& saved, MatrixGroup group) const {
  for (int k = 0; k <= N_; ++k) {
    const ocp::OcpQpStage &a = qp[k], &b = saved[k];
    const bool same = group == MatrixGroup::Dynamics
                          ? bitwise_equal(a.A, b.A) && bitwise_equal(a.B, b.B)
                          : bitwise_equal(a.Q, b.Q) && bitwise_equal(a.S, b.S) && bitwise_equal(a.R, b.R);
    if (!same) return false;
  }
  return true;
}

bool Condenser::changed_rows(const ocp::OcpQp& qp, const ocp::OcpQp& saved, bool forget) {
  bool changed = false;
  for (int k = 0; k < N_; ++k) {
    const ocp::OcpQpStage &a = qp[k], &b = saved[k];
    if (bitwise_equal(a.C, b.C) && bitwise_equal(a.D, b.D)) continue;
    changed = true;
    if (!forget) return true;
    for (int i = 0; i < nh_; ++i) {
      bool same = true;
      for (int j = 0; j < nx_ && same; ++j) same = std::memcmp(&a.C(i, j), &b.C(i, j), sizeof(double)) == 0;
      for (int j = 0; j < nu_ && same; ++j) same = std::memcmp(&a.D(i, j), &b.D(i, j), sizeof(double)) == 0;
      if (!same) bank_valid_[row_key({k, i, true})] = 0;
    }
  }
  return changed;
}

bool Condenser::snapshot_matches(const ocp::OcpQp& qp) {
  if (snapshots_.size() <= static_cast<std::size_t>(layout_id_)) return false;
  const Snapshot& s = snapshots_[static_cast<std::size_t>(layout_id_)];
  if (!s.valid) return false;
  const ocp::OcpQp& matrices = borrows_saved(s) ? saved_ : s.matrices;
  if (!same_matrices(qp, matrices, MatrixGroup::Dynamics) || !same_matrices(qp, matrices, MatrixGroup::Cost))
    return false;
  // Of C, D only the rows of this layout count: the others do not reach the dense QP.
  for (const Row& r : rows_) {
    if (!r.path) continue;
    const ocp::OcpQpStage &a = qp[r.stage], &b = matrices[r.stage];
    for (int j = 0; j < nx_; ++j)
      if (std::memcmp(&a.C(r.index, j), &b.C(r.index, j), sizeof(double)) != 0) return false;
    for (int j = 0; j < nu_; ++j)
      if (std::memcmp(&a.D(r.index, j), &b.D(r.index, j), sizeof(double)) != 0) return false;
  }
  return true;
}

void Condenser::take_snapshot() {
  if (layout_id_ < 0) return;
  if (snapshots_.size() <= static_cast<std::size_t>(layout_id_)) snapshots_.resize(static_cast<std::size_t>(layout_id_) + 1);
  Snapshot& s = snapshots_[static_cast<std::size_t>(layout_id_)];
  s.borrowed = true;  // saved_ holds qp's matrices: copied only when it changes
  s.borrowed_version = saved_version_;
  s.H = H_;
  s.Gx0 = Gx0_;
  s.valid = true;
}

void Condenser::copy_matrices(const ocp::OcpQp& qp, ocp::OcpQp& to, bool dynamics) const {
  if (to.horizon != N_) to = ocp::OcpQp(N_, nx_, nu_, nh_);  // once
  for (int k = 0; k <= N_; ++k) {
    ocp::OcpQpStage& t = to[k];
    const ocp::OcpQpStage& s = qp[k];
    if (dynamics) t.A = s.A, t.B = s.B, t.Q = s.Q, t.S = s.S, t.R = s.R;
    t.C = s.C, t.D = s.D;
  }
}

void Condenser::save_matrices(const ocp::OcpQp& qp, bool dynamics) {
  for (Snapshot& s : snapshots_)  // the snapshots that borrow saved_ take their own copy first
    if (s.valid && borrows_saved(s)) {
      copy_matrices(saved_, s.matrices, true);
      s.borrowed = false;
    }
  ++saved_version_;
  copy_matrices(qp, saved_, dynamics);
  matrices_valid_ = true;
}

void Condenser::swap_layout_storage(int layout) {
  if (layout < 0) return;
  if (parked_.size() <= static_cast<std::size_t>(layout)) parked_.resize(static_cast<std::size_t>(layout) + 1);
  LayoutStorage& p = parked_[static_cast<std::size_t>(layout)];
  A_.swap(p.A), Ax0_.swap(p.Ax0), Grx0_.swap(p.Grx0);
  lbA_.swap(p.lbA), ubA_.swap(p.ubA), gr_.swap(p.gr), lbAr_.swap(p.lbAr), ubAr_.swap(p.ubAr);
  qp::QpProblem& r = p.reduced;
  reduced_.H.swap(r.H), reduced_.g.swap(r.g), reduced_.A.swap(r.A), reduced_.lb.swap(r.lb);
  reduced_.ub.swap(r.ub), reduced_.lbA.swap(r.lbA), reduced_.ubA.swap(r.ubA);
}

void Condenser::identify_layout() {
  for (std::size_t id = 0; id < layouts_.size(); ++id)
    if (layouts_[id].free == free_ && layouts_[id].rows == rows_) {
      layout_id_ = static_cast<int>(id);
      return;
    }
  if (layouts_.size() == static_cast<std::size_t>(kMaxLayouts)) {
    layout_id_ = -1;
    return;
  }
  layouts_.push_back({free_, rows_});  // allocates, once per new layout
  layout_id_ = static_cast<int>(layouts_.size()) - 1;
}

// Entry (stage k, index i) of this layout ← entry (k + 1, i) of the previous condense's layout.
void Condenser::build_shift_maps() {
  std::fill(previous_free_index_.begin(), previous_free_index_.end(), -1);
  for (std::size_t a = 0; a < previous_free_.size(); ++a)
    previous_free_index_[static_cast<std::size_t>(previous_free_[a])] = static_cast<int>(a);
  std::fill(previous_row_index_.begin(), previous_row_index_.end(), -1);
  for (std::size_t c = 0; c < previous_rows_.size(); ++c)
    previous_row_index_[row_key(previous_rows_[c])] = static_cast<int>(c);
  next_free_.assign(free_.size(), -1);
  for (std::size_t a = 0; a < free_.size(); ++a) {
    const int later = free_[a] + nu_;
    if (later < N_ * nu_) next_free_[a] = previous_free_index_[static_cast<std::size_t>(later)];
  }
  next_row_.assign(rows_.size(), -1);
  for (std::size_t c = 0; c < rows_.size(); ++c) {
    if (rows_[c].stage >= N_) continue;
    const Row later{rows_[c].stage + 1, rows_[c].index, rows_[c].path};
    if (later.path && later.stage >= N_) continue;
    next_row_[c] = previous_row_index_[row_key(later)];
  }
}

void Condenser::shift_working_set(const qp::WorkingSet& previous, qp::WorkingSet& shifted) const {
  if (previous.bounds.size() != previous_free_.size() ||
      previous.constraints.size() != previous_rows_.size())
    throw std::invalid_argument(
        "Condenser::shift_working_set: the working set has another layout than the previous QP");
  shifted.bounds.resize(free_.size());
  shifted.constraints.resize(rows_.size());
  for (std::size_t a = 0; a < free_.size(); ++a)
    shifted.bounds[a] = next_free_[a] < 0
                            ? qp::ActiveSide::Inactive
                            : previous.bounds[static_cast<std::size_t>(next_free_[a])];
  for (std::size_t c = 0; c < rows_.size(); ++c)
    shifted.constraints[c] = next_row_[c] < 0
                                 ? qp::ActiveSide::Inactive
                                 : previous.constraints[static_cast<std::size_t>(next_row_[c])];
}

void Condenser::add_state_least_squares(const std::vector<StateTerm>& terms, const VectorXd& target,
                                        double weight) {
  if (!source_) throw std::logic_error("Condenser::add_state_least_squares before condense");
  const int rows = static_cast<int>(target.size()), nf = n_free(), nU = N_ * nu_;
  if (ls_J_.rows() != rows || ls_J_.cols() != nf) ls_J_.resize(rows, nf);
  if (ls_Jx0_.rows() != rows) ls_Jx0_.resize(rows, nx_);
  ls_J_.setZero();
  ls_Jx0_.setZero();
  ls_r_ = -target;
  for (const StateTerm& t : terms) {
    if (t.row < 0 || t.row >= rows || t.stage < 0 || t.stage > N_ || t.index < 0 || t.index >= nx_)
      throw std::invalid_argument("Condenser::add_state_least_squares: term (row " +
                                  std::to_string(t.row) + ", stage " + std::to_string(t.stage) +
                                  ", index " + std::to_string(t.index) + ") is out of range");
    // Δx_k[i] = M_k[i] · (Δx_0, 1, U), U = E z + u_fixed.
    const auto m = M_.row(t.stage * nx_ + t.index);
    ls_Jx0_.row(t.row) += t.coefficient * m.head(nx_);
    ls_r_(t.row) += t.coefficient * (m(nx_) + m.tail(nU).dot(u_fixed_));
    for (int a = 0; a < nf; ++a)
      ls_J_(t.row, a) += t.coefficient * m(nx_ + 1 + free_[static_cast<std::size_t>(a)]);
  }
  reduced_.H.noalias() += weight * ls_J_.transpose() * ls_J_;
  gr_.noalias() += weight * ls_J_.transpose() * ls_r_;
  Grx0_.noalias() += weight * ls_J_.transpose() * ls_Jx0_;
}

void Condenser::add_path_control_terms(const std::vector<ControlTerm>& terms) {
  if (!source_) throw std::logic_error("Condenser::add_path_control_terms before condense");
  std::fill(row_position_.begin(), row_position_.end(), -1);
  for (std::size_t c = 0; c < rows_.size(); ++c) row_position_[row_key(rows_[c])] = static_cast<int>(c);
  std::fill(free_position_.begin(), free_position_.end(), -1);
  for (std::size_t a = 0; a < free_.size(); ++a) free_position_[static_cast<std::size_t>(free_[a])] = static_cast<int>(a);
  for (const ControlTerm& t : terms) {
    if (t.stage < 0 || t.stage >= N_ || t.index < 0 || t.index >= nh_ || t.control_stage < 0 ||
        t.control_stage >= N_ || t.control_index < 0 || t.control_index >= nu_)
      throw std::invalid_argument("Condenser::add_path_control_terms: term (stage " + std::to_string(t.stage) +
                                  ", row " + std::to_string(t.index) + ", control stage " +
                                  std::to_string(t.control_stage) + ", control " + std::to_string(t.control_index) +
                                  ") is out of range");
    const int row = row_position_[row_key({t.stage, t.index, true})];
    if (row < 0) continue;  // no finite bound: not a row of the dense QP
    const int control = t.control_stage * nu_ + t.control_index;
    const int free = free_position_[static_cast<std::size_t>(control)];
    if (free >= 0) {
      reduced_.A(row, free) += t.coefficient;
    } else {  // fixed: U = u_fixed there
      lbAr_(row) -= t.coefficient * u_fixed_(control);
      ubAr_(row) -= t.coefficient * u_fixed_(control);
    }
  }
}

void Condenser::embed(const Eigen::Ref<const VectorXd>& dx0) {
  if (!source_) throw std::logic_error("Condenser::embed before condense");
  if (dx0.size() != nx_)
    throw std::invalid_argument("Condenser::embed: dx0 has " + std::to_string(dx0.size()) +
                                " entries, needs nx = " + std::to_string(nx_));
  dx0_ = dx0;
  reduced_.g = gr_;
  reduced_.g.noalias() += Grx0_ * dx0;
  reduced_.lbA = lbAr_;
  reduced_.lbA.noalias() -= Ax0_ * dx0;
  reduced_.ubA = ubAr_;
  reduced_.ubA.noalias() -= Ax0_ * dx0;
}

void Condenser::first_control(const qp::QpResult& solution, Eigen::Ref<VectorXd> du0) const {
  for (int i = 0; i < nu_; ++i) du0(i) = u_fixed_(i);
  for (int a = 0; a < n_free() && free_[static_cast<std::size_t>(a)] < nu_; ++a)
    du0(free_[static_cast<std::size_t>(a)]) = solution.x(a);
}

void Condenser::expand_primal(const qp::QpResult& solution, Eigen::Ref<VectorXd> dw) const {
  U_ = u_fixed_;
  for (int a = 0; a < n_free(); ++a) U_(free_[static_cast<std::size_t>(a)]) = solution.x(a);
  const int nz = nx_ + nu_;
  dw.head(nx_) = dx0_;
  for (int k = 0; k < N_; ++k) {
    const ocp::OcpQpStage& s = (*source_)[k];
    dw.segment(k * nz + nx_, nu_) = U_.segment(k * nu_, nu_);
    auto next = dw.segment((k + 1) * nz, nx_);
    next = s.b;
    next.noalias() += s.A * dw.segment(k * nz, nx_);
    next.noalias() += s.B * U_.segment(k * nu_, nu_);
  }
}

void Condenser::expand_dual(const qp::QpResult& solution, const Eigen::Ref<const VectorXd>& dw,
                            Eigen::Ref<VectorXd> lambda, Eigen::Ref<VectorXd> nu) const {
  const int nz = nx_ + nu_, block = nx_ + nh_;
  lambda.setZero();
  nu.setZero();
  const auto lambda_defect = [&](int k) { return lambda.segment(nx_ + k * block, nx_); };
  const auto lambda_path = [&](int k) { return lambda.segment(nx_ + k * block + nx_, nh_); };
  // Rows: path constraints λ_h = −y (Ipopt's sign), state bounds ν = y.
  for (int c = 0; c < n_rows(); ++c) {
    const Row& rw = rows_[static_cast<std::size_t>(c)];
    const double y = solution.y_constraints(c);
    if (rw.path)
      lambda(nx_ + rw.stage * block + nx_ + rw.index) = -y;
    else
      nu(rw.stage * nz + rw.index) = y;
  }
  // Control bounds: free ones from the QP; fixed ones from the condensed stationarity
  // y_b = H U + g(Δx_0) − Aᵀ y_c.
  for (int a = 0; a < n_free(); ++a) {
    const int c = free_[static_cast<std::size_t>(a)];
    nu((c / nu_) * nz + nx_ + c % nu_) = solution.y_bounds(a);
  }
  if (!fixed_.empty()) {
    U_ = u_fixed_;
    for (int a = 0; a < n_free(); ++a) U_(free_[static_cast<std::size_t>(a)]) = solution.x(a);
    stationarity_.noalias() = H_ * U_;
    stationarity_ += g_;
    stationarity_.noalias() += Gx0_ * dx0_;
    stationarity_.noalias() -= A_.transpose() * solution.y_constraints;
    for (int c : fixed_) nu((c / nu_) * nz + nx_ + c % nu_) = stationarity_(c);
  }
  // Dynamics multipliers backwards from the states' stationarity:
  //   λ_{k−1} = Q_k Δx_k + S_kᵀ Δu_k + q_k + A_kᵀ λ_k + C_kᵀ λ_h,k − ν_x,k,  λ_{N−1} = Q_N Δx_N +
  //   q_N − ν_x,N, λ_init = −(Q_0 Δx_0 + S_0ᵀ Δu_0 + q_0 + A_0ᵀ λ_0 + C_0ᵀ λ_h,0).
  for (int k = N_; k >= 0; --k) {
    const ocp::OcpQpStage& s = (*source_)[k];
    lambda_next_.noalias() = s.Q * dw.segment(k * nz, nx_);
    lambda_next_ += s.q;
    if (k < N_) {
      lambda_next_.noalias() += s.S.transpose() * dw.segment(k * nz + nx_, nu_);
      lambda_next_.noalias() += s.A.transpose() * lambda_defect(k);
      if (nh_ > 0) lambda_next_.noalias() += s.C.transpose() * lambda_path(k);
    }
    if (k > 0) {
      lambda_defect(k - 1) = lambda_next_ - nu.segment(k * nz, nx_);
    } else {
      lambda.head(nx_) = -lambda_next_;
    }
  }
}

}  // namespace stride::solvers
