#pragma once
// Condensing: the states of the structured QP (ocp/ocp_qp.hpp) are eliminated through the
// dynamics, leaving a dense QP in the controls U = (Δu_0, …, Δu_{N−1}) that the dense QP solver
// takes. The predictions run forward, the Hessian's blocks come from a backward recursion of
// the free response's cost-to-go Hessians P_k (the Lyapunov recursion of (2.40)–(2.42)'s
// prediction matrices):
//
//   Δx_k = Σ_{j<k} G_{k,j} Δu_j + Φ_k Δx_0 + γ_k,   G_{j+1,j} = B_j, G_{k+1,j} = A_k G_{k,j},
//                                                    Φ_0 = I, Φ_{k+1} = A_k Φ_k, γ_{k+1} = A_k γ_k
//                                                    + b_k
//   P_N = Q_N,  P_k = Q_k + A_kᵀ P_{k+1} A_k
//   H_{ij} = δ_ij R_i + [i > j] S_i G_{i,j} + B_iᵀ P_{i+1} G_{i+1,j}      (i ≥ j)
//
// O(N² nx² nu / 2 + N nx³) for the predictions, O(N nx³) for P, O(N² nu² nx / 2) for H.
// The measured-state step Δx_0 = x̄0 − x_0 enters only the gradient and the constraint bounds,
// linearly: `condense` (the preparation phase) does everything that does not depend on it,
// `embed` (the feedback phase) adds it in O(N·nu·nx + m·nx). Controls with equal bounds are
// eliminated before the QP (fixed-variable elimination); `expand` recovers the full step and
// the multipliers of the multiple-shooting NLP (Ipopt's sign convention, nlp_result.hpp).
//
// Rows of the dense QP: per stage k = 0..N, the state bounds of stage k (k ≥ 1) with a finite
// side, then the path constraints of stage k with a finite side.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include <stride/ocp/ocp_qp.hpp>
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/problem.hpp>

namespace stride::solvers {

class Condenser {
 public:
  Condenser(int horizon, int nx, int nu, int nh);

  /// Preparation: everything but Δx_0. The QP's size (free controls, rows) may change only
  /// when which bounds are finite or equal changes; check n_free() / n_rows() afterwards.
  void condense(const ocp::OcpQp& qp);
  /// Feedback: the QP for Δx_0 = dx0 [nx], in `qp()`.
  void embed(const Eigen::Ref<const Eigen::VectorXd>& dx0);
  /// The dense QP in the free controls (valid after condense + embed).
  const qp::QpProblem& qp() const { return reduced_; }
  /// One term of a linear combination of states: coefficient · Δx_stage[index].
  struct StateTerm {
    int row;  // the residual it belongs to, 0..rows−1
    int stage, index;
    double coefficient;
  };
  /// Adds ½ w Σ_r (Σ_{t ∈ row r} coefficient_t Δx_{stage_t}[index_t] − target_r)² to the QP: a
  /// least-squares cost that couples the states of several stages (the two-step mean velocity
  /// (2.29)), folded into the dense QP through the state predictions as γ U_pᵀEᵀEU_p is in
  /// (2.55). Call after condense and before embed; undone by the next condense.
  void add_state_least_squares(const std::vector<StateTerm>& terms, const Eigen::VectorXd& target,
                               double weight);
  /// One term of a path constraint that reads a control of another stage: the row `index` of
  /// stage `stage`'s path constraints gains coefficient · Δu_{control_stage}[control_index].
  /// Multiple shooting writes stage k's constraints on (x_k, u_k) only; a constraint that
  /// reads a later decision (the three-mass CoP (3.50) reads the swing leg's previewed
  /// landing, (3.49)) is added to the dense QP this way.
  struct ControlTerm {
    int stage, index;
    int control_stage, control_index;
    double coefficient;
  };
  /// Adds the terms to the dense QP's rows: a free control's into A, a fixed one's into the
  /// bounds; a term on a row without a finite bound is dropped. Call after condense and before
  /// embed; undone by the next condense. expand_dual does not see them.
  void add_path_control_terms(const std::vector<ControlTerm>& terms);
  /// Adds δ to the diagonal of the QP's Hessian (regularisation of an indefinite exact
  /// Hessian); undone by the next condense.
  void add_to_hessian_diagonal(double delta) { reduced_.H.diagonal().array() += delta; }
  /// Whether the last condense reused condensed matrices instead of computing them: A, B, Q, S,
  /// R, C, D and the rows as at the previous condense, or as at this layout's last one (which
  /// controls are fixed may change).
  bool reused_matrices() const { return reused_; }
  int n_free() const { return static_cast<int>(free_.size()); }
  int n_rows() const { return static_cast<int>(rows_.size()); }
  /// Which layout (free controls and rows) the last condense had: one number per distinct
  /// layout seen, 0, 1, …, for up to kMaxLayouts of them, −1 for layouts beyond. A gait cycles
  /// through a few layouts, and a QP solver kept per layout finds its factorisation cached
  /// when the matrices repeat with it.
  int layout_id() const { return layout_id_; }
  static constexpr int kMaxLayouts = 64;

  /// The full step from the QP's solution: Δw [N(nx+nu)+nx] in multiple-shooting layout.
  void expand_primal(const qp::QpResult& solution, Eigen::Ref<Eigen::VectorXd> dw) const;
  /// Multipliers of the multiple-shooting NLP at the QP's solution (call after expand_primal,
  /// passing its dw): constraint multipliers λ [nx + N(nx+nh)] (Ipopt's sign: ∇f + Jᵀλ − ν = 0)
  /// and signed bound multipliers ν [n_variables] (ν = z_lower − z_upper).
  void expand_dual(const qp::QpResult& solution, const Eigen::Ref<const Eigen::VectorXd>& dw,
                   Eigen::Ref<Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> nu) const;
  /// The first control step Δu_0 [nu] of a solution, without a full expansion.
  void first_control(const qp::QpResult& solution, Eigen::Ref<Eigen::VectorXd> du0) const;

  /// A warm start for this QP from `previous`, the working set of the QP of the previous
  /// condense (its layout may differ: a gait schedule moves which controls are free and which
  /// rows are finite), moved one stage forward — the entry of stage k+1 becomes that of stage k;
  /// entries without a counterpart are inactive (the thesis' shifted warm start, §2.5.2).
  void shift_working_set(const qp::WorkingSet& previous, qp::WorkingSet& shifted) const;

  /// The state prediction Δx_k = Σ G_{k,j} Δu_j + Φ_k Δx_0 + γ_k, stacked over k = 0..N:
  /// G [(N+1)nx × N·nu], Φ [(N+1)nx × nx], γ [(N+1)nx] — for an LTI model the prediction
  /// matrices of (2.40)–(2.42).
  auto prediction_controls() const { return M_.rightCols(N_ * nu_); }
  auto prediction_initial_state() const { return M_.leftCols(nx_); }
  auto prediction_offset() const { return M_.col(nx_); }
  /// The full (unreduced) condensed Hessian and gradient, for tests [N·nu].
  const Eigen::MatrixXd& full_hessian() const { return H_; }
  const Eigen::VectorXd& full_gradient() const { return g_; }

 private:
  struct Row {
    int stage, index;
    bool path;  // a path constraint (else a state bound)
    bool operator==(const Row&) const = default;
  };
  struct Layout {
    std::vector<int> free;
    std::vector<Row> rows;
  };
  int N_, nx_, nu_, nh_;
  const ocp::OcpQp* source_ = nullptr;
  std::vector<Row> rows_;
  std::vector<int> free_, fixed_;   // control indices 0..N·nu−1
  std::vector<Row> previous_rows_;  // the layout of the previous condense
  std::vector<int> previous_free_;
  std::vector<int> next_free_,
      next_row_;  // the previous layout's free variable / row one stage later, or −1
  std::vector<int> previous_free_index_;  // control c → its index in previous_free_, or −1 [N·nu]
  std::vector<int> previous_row_index_;  // (stage, kind, index) → position in previous_rows_, or −1
  void build_shift_maps();
  void identify_layout();  // layout_id_ of (free_, rows_), registering a new one
  std::vector<Layout> layouts_;
  int layout_id_ = -1;
  // The members sized by a layout (A_ … reduced_ below), parked per layout while another is in
  // use; swap_layout_storage exchanges a layout's parked set with the members (O(1)).
  struct LayoutStorage {
    Eigen::MatrixXd A, Ax0, Grx0;
    Eigen::VectorXd lbA, ubA, gr, lbAr, ubAr;
    qp::QpProblem reduced;
  };
  std::vector<LayoutStorage> parked_;
  void swap_layout_storage(int layout);  // no-op for −1
  // Every row the dense QP may have, (stage, kind, index) → A row and Ax0 row, kept while
  // A, B and the C, D of the stages do not change: a layout change then copies rows instead of
  // recomputing them.
  std::size_t row_key(const Row& r) const {
    return static_cast<std::size_t>(r.stage * (nx_ + nh_) + (r.path ? nx_ : 0) + r.index);
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> bank_A_, bank_Ax0_;
  std::vector<char> bank_valid_;
  // M (only its column γ unless `forward`), P, H, ∂g/∂Δx_0, g
  void condense_matrices(const ocp::OcpQp& qp, bool forward);
  void predict_offsets(const ocp::OcpQp& qp);       // M's column γ: O(N nx²)
  void condense_vectors(const ocp::OcpQp& qp);      // only what b, q, r change: O(N nx²)
  void condense_gradient(const ocp::OcpQp& qp);     // g from M's column γ: O(N nx²)
  void condense_rows(const ocp::OcpQp& qp);         // the rows from M (or the bank): O(m N nx nu)
  void condense_row_vectors(const ocp::OcpQp& qp);  // only the rows' bounds: O(m nx)
  // A, B (Dynamics) or Q, S, R (Cost) equal to those of `saved`.
  enum class MatrixGroup { Dynamics, Cost };
  bool same_matrices(const ocp::OcpQp& qp, const ocp::OcpQp& saved, MatrixGroup group) const;
  // Whether a C or D differs from `saved`'s; with `forget`, marks the bank rows whose C, D row
  // changed as stale.
  bool changed_rows(const ocp::OcpQp& qp, const ocp::OcpQp& saved, bool forget);
  // C, D, and A…R if `dynamics`, into `to` (or saved_).
  void copy_matrices(const ocp::OcpQp& qp, ocp::OcpQp& to, bool dynamics) const;
  void save_matrices(const ocp::OcpQp& qp, bool dynamics);
  ocp::OcpQp saved_;  // the matrices of the last full condense
  std::uint64_t saved_version_ = 0;  // counts the changes of saved_
  bool matrices_valid_ = false, reused_ = false;
  bool hessian_of_saved_ = true;  // H_, Gx0_ are those of saved_ (not of a snapshot)
  // Per layout, the matrices of its last full condense and the H, ∂g/∂Δx_0 they gave (its rows
  // are parked with the layout): a layout that meets the same matrices again (a periodic LTV
  // problem) takes them instead of condensing. Allocated once per layout. A snapshot taken
  // right after saved_ got the same matrices borrows saved_'s instead of copying them, and is
  // given its own copy only when saved_ changes (never, for an LTI model and a fixed cost).
  struct Snapshot {
    ocp::OcpQp matrices;            // valid unless it borrows saved_'s
    bool borrowed = false;          // its matrices are saved_'s while saved_version_ equals:
    std::uint64_t borrowed_version = 0;
    Eigen::MatrixXd H, Gx0;
    bool valid = false;
  };
  std::vector<Snapshot> snapshots_;
  bool snapshot_matches(const ocp::OcpQp& qp);
  bool borrows_saved(const Snapshot& s) const { return s.borrowed && s.borrowed_version == saved_version_; }
  void take_snapshot();  // of this layout: saved_ (borrowed), H_, Gx0_
  // Row block k: M_k = [Φ_k γ_k G_{k,0} … G_{k,N−1}] [(N+1)nx × (nx + 1 + N·nu)] (only the
  // first nx + 1 + k·nu columns are used).
  Eigen::MatrixXd M_;
  Eigen::MatrixXd P_;      // row block k: P_k = Q_k + A_kᵀ P_{k+1} A_k [(N+1)nx × nx]
  Eigen::MatrixXd PA_, F_;  // scratch: P_{k+1} A_k [nx × nx], B_iᵀ P_{i+1} [nu × nx]
  Eigen::MatrixXd T_;  // one control block row of [∂g/∂Δx_0, ·, H] [nu × (nx+1+N·nu)]
  Eigen::VectorXd z_;  // z_k = Q_k γ_k + q_k + A_kᵀ z_{k+1} [(N+1)nx]
  // Full condensed QP: g(Δx_0) = g_ + Gx0_ Δx_0; rows A_ U, bounds lbA_ − Ax0_ Δx_0.
  Eigen::MatrixXd H_, Gx0_, A_, Ax0_;
  Eigen::VectorXd g_, lb_, ub_, lbA_, ubA_, u_fixed_;
  // Reduced (free controls): g = gr_ + Grx0_ Δx_0, bounds lbAr_ − Ax0_ Δx_0.
  Eigen::MatrixXd Grx0_;
  Eigen::VectorXd gr_, lbAr_, ubAr_;
  qp::QpProblem reduced_;
  Eigen::VectorXd dx0_;                       // of the last embed [nx]
  mutable Eigen::VectorXd U_, stationarity_;  // scratch [N·nu]
  mutable Eigen::VectorXd lambda_next_;       // scratch [nx]
  Eigen::MatrixXd ls_J_, ls_Jx0_;             // add_state_least_squares: ∂r/∂z, ∂r/∂Δx_0
  Eigen::VectorXd ls_r_;                      // its residual at z = 0, Δx_0 = 0
  std::vector<int> row_position_, free_position_;  // add_path_control_terms: row key / control → position, or −1
};

}  // namespace stride::solvers
