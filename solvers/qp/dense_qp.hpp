#pragma once
// Dense strictly convex QP, the dual active-set method of Goldfarb & Idnani (1983):
//
//   min ½ xᵀHx + gᵀx   s.t.   lb ≤ x ≤ ub,   lbA ≤ A x ≤ ubA        (H ≻ 0)
//
// in range-space form. With H = LLᵀ (factorised once per distinct H) and v = Lᵀx the problem
// is the projection of v₀ = −L⁻¹g onto the constraints L⁻¹n ᵀ v ≥ b; the transformed normals
// L⁻¹n are computed once per constraint while H and A are unchanged. The active set keeps only
// the upper triangular R of its transformed normals B = [L⁻¹n_j] (BᵀB = RᵀR): adding a
// constraint appends a column (seminormal equations with iterative refinement), dropping one
// restores R by Givens rotations of its rows, and a warm start factorises all of its normals at
// once (Cholesky of cached inner products while H and A repeat, else one Householder QR).
// Bounds are constraints with unit normals. A two-sided constraint is one constraint, active at
// its lower or upper side; lb == ub makes it an equality, always active. Soft rows (ℓ1 penalty,
// SoftConstraintQpSolver in soft_constraints.hpp) are handled by the same method.
//
// Multiplier convention (one signed vector per kind, used by kkt.hpp as well):
//   H x + g − y_bounds − Aᵀ y_constraints = 0,
//   y ≥ 0 when active at the lower side, y ≤ 0 at the upper side, 0 when inactive,
//   any sign for an equality (lb == ub).
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <stride/solvers/qp/kkt.hpp>
#include <stride/solvers/qp/problem.hpp>

namespace stride::solvers::qp {

/// Where a bound or constraint is active.
enum class ActiveSide : std::int8_t { Inactive = 0, Lower = 1, Upper = 2, Equality = 3 };

/// The working set: one entry per bound and per constraint. Output of a solve, and a warm start
/// for the next one (in MPC: the previous sample's set, shifted).
struct WorkingSet {
  std::vector<ActiveSide> bounds;       // [n]
  std::vector<ActiveSide> constraints;  // [m]
};

enum class QpStatus {
  Solved,          // the final check passed: KktResiduals::max_scaled() ≤ QpSettings::accuracy
  Inaccurate,      // the method ended, but neither the final KKT check nor an infeasibility
                   // certificate passed (ill-conditioned or nearly infeasible data): x is the
                   // best point found, kkt its residuals, message says which check failed
  Infeasible,      // certified: a dual ray (y_bounds, y_constraints) with y_b + Aᵀy_c ≈ 0 and a
                   // positive margin Σ lb·y⁺ − ub·y⁻ (QpResult::certificate_margin)
  NotConvex,       // H is not numerically positive definite (smallest Cholesky pivot, relative)
  IterationLimit,  // max_iterations dual steps without reaching optimality
  InvalidInput,    // wrong sizes, NaN/inf in H, g, A, NaN in bounds, lb > ub, bad warm start, or
                   // data whose solution double cannot represent (x or the objective overflows)
};

/// "solved", "infeasible", ...
const char* to_string(QpStatus status);

/// Settings; validated by the DenseQpSolver constructor (std::invalid_argument naming the field).
struct QpSettings {
  int max_iterations = 1000;          // dual steps (adds + drops) per solve, >= 1
  double tolerance = 1e-10;           // a constraint nᵀx ≥ b is violated when its residual exceeds
                                      // tolerance · (1 + |b| + ‖n‖₂ ‖x‖∞); in (0, 1)
  double dependency_tolerance = 1e-10;  // a normal n is linearly dependent on the active ones
                                        // when the part of L⁻¹n orthogonal to theirs is
                                        // ≤ this · ‖L⁻¹n‖; in (0, 1)
  double convexity_tolerance = 1e-13;   // NotConvex when min L_ii² < this · max H_ii (numerically
                                        // singular: min L_ii² ≥ λ_min, so cond(H) up to 1/this
                                        // is accepted); in [0, 1)
  double accuracy = 1e-9;               // Solved only when the relative KKT residuals
                                        // (KktResiduals::max_scaled) are ≤ this; in (0, 1)
  double symmetry_tolerance = 1e-12;    // InvalidInput when |H_ij − H_ji| > this · max |H|; >= 0
};

/// Everything a solve returns. For a status other than Solved, x and the multipliers are the
/// last iterate (not a solution); for InvalidInput they are zero; for Infeasible the multipliers
/// are the certificate: y_bounds + Aᵀy_constraints ≈ 0 (y ≥ 0 on lower sides, ≤ 0 on upper ones)
/// with Σ lb_c·y_c⁺ − ub_c·y_c⁻ > 0, which no x can satisfy.
struct QpResult {
  QpStatus status = QpStatus::InvalidInput;
  std::string message;               // why, for any status but Solved; names the field or constraint
  Eigen::VectorXd x;                 // [n]
  Eigen::VectorXd y_bounds;          // [n], sign convention above
  Eigen::VectorXd y_constraints;     // [m]
  WorkingSet working_set;
  double objective = 0.0;            // ½ xᵀHx + gᵀx
  int iterations = 0;                // dual steps of the main loop (the equalities and a warm
                                     // start's set, factorised before it, are not counted)
  int warm_start_dropped = 0;        // warm-start entries left out (dependent, wrong-sign, invalid)
  int refinements = 0;               // rounds of iterative refinement of the active set's KKT
                                     // system (the final check, or before a certificate); 0 mostly
  KktResiduals kkt;
  // Infeasible: the certificate's margin Σ lb·y⁺ − ub·y⁻ and its residual ‖y_b + Aᵀy_c‖∞, each
  // relative to Σ |y_c| (‖n_c‖₂ (1 + ‖x‖∞) + |b_c|); 0 otherwise.
  double certificate_margin = 0.0;
  double certificate_residual = 0.0;
};

/// Solves QPs of one size (n variables, m general constraints). The workspaces are sized in the
/// constructor; a solve of a valid problem of that size does not allocate. Not thread-safe: one
/// solver per thread. Keep one solver per QP sequence: it caches, per H and A, the factorisation,
/// the transformed normals and (for n + m ≤ 512, (n + m)² doubles) their inner products.
class DenseQpSolver {
 public:
  DenseQpSolver(int n, int m, QpSettings settings = {});

  /// Solves `problem`; from `warm_start` (a working set of a previous solve) if non-null. The
  /// result lives in the solver and is overwritten by the next solve.
  const QpResult& solve(const QpProblem& problem, const WorkingSet* warm_start = nullptr);

  /// As solve(), for a problem whose H and A are bitwise those of the last prepare() or solve()
  /// — the caller's promise (the RTI feedback phase after prepare(); an LTI MPC whose matrices
  /// do not change): they are then neither read nor compared, only g and the bounds are. Without
  /// cached matrices of the last prepare() or solve() (a fresh solver, or invalid or not convex
  /// last matrices) it is solve(). Builds without NDEBUG check the promise.
  const QpResult& solve_same_matrices(const QpProblem& problem, const WorkingSet* warm_start = nullptr);

  /// Factorises H and caches A ahead of solves of problems with this H and A (the RTI
  /// preparation phase: only g and the bounds change at feedback time, and the solve then finds
  /// its factors ready). False if the sizes are wrong, H or A is not finite, H is not symmetric
  /// or not positive definite — the solve reports why.
  bool prepare(const QpProblem& problem);

  /// Writes every memory page of the workspace once, leaving every value as it is, so that no
  /// later solve takes a page fault on its first touch of a buffer (a fresh solver's pages are
  /// mapped lazily, and a fault costs microseconds in a virtual machine). For a real-time loop,
  /// before it starts; a solver built for one cold solve has no use for it.
  void touch_workspace();

  int n() const { return n_; }
  int m() const { return m_; }
  const QpSettings& settings() const { return settings_; }

 private:
  friend class SoftConstraintQpSolver;

  // The soft rows of a softened solve (soft_constraints.hpp): row k with a finite penalty ρ_k is
  // lbA_k − s_k ≤ A_k x ≤ ubA_k + s_k, s_k ≥ 0, at the cost ρ_k (s_k + ½ η s_k²). The slack
  // enters v-space as one more coordinate √(ηρ_k) s_k, used only while the slack is free; while
  // s_k = 0 is held (its bound active) the row acts as a hard row whose multiplier must stay
  // ≤ ρ_k (the multiplier of s_k ≥ 0 is ρ_k − |y_k|), so R never holds slack bounds.
  struct Softening {
    const Eigen::VectorXd* penalty = nullptr;             // ρ [m], +inf for a hard row
    double regularization = 1e-6;                         // η > 0
    const std::vector<std::uint8_t>* released = nullptr;  // warm start [m]: slack free, or null
  };
  const QpResult& solve_impl(const QpProblem& problem, const WorkingSet* warm_start, const Softening* soft,
                             bool same_matrices = false);
  void reserve_active(int capacity);  // sizes the active-set workspace for `capacity` constraints

  bool validate(const QpProblem& problem, const WorkingSet* warm_start, bool same_matrices);
  // Sizes, finiteness, symmetry of H and A; sets same_H_, same_A_ (without comparing them if
  // `same_matrices`, the caller's promise, and the caches exist).
  bool validate_matrices(const QpProblem& problem, bool same_matrices = false);
  bool all_finite(const char* name, Eigen::Ref<const Eigen::MatrixXd> M);  // else fail(), naming the entry
  void fail(QpStatus status, std::string message);
  bool factorize(const QpProblem& problem);  // H = LLᵀ and the caches of H and A; false: NotConvex
  // Constraint c: 0..n−1 the bounds x_c, n..n+m−1 the rows A_(c−n), n+m..n+2m−1 the slack
  // bounds s_k ≥ 0 of soft rows. side: +1 lower, −1 upper; the constraint in the method's form
  // is side · (value − bound) + s ≥ 0 (s: the row's slack, 0 for hard rows and held slacks).
  double bound(int c, int side) const;
  double slack(int c, int side) const;  // from x_ (and the slacks), fresh
  double normal_norm(int c) const;      // ‖n_c‖₂ in x-space
  void add_normal(int c, double weight, Eigen::VectorXd& v) const;  // v += weight · n_c (c < n + m)
  // The residual above which constraint c is violated: tolerance · (1 + |b| + ‖n_c‖ ‖x‖∞), the
  // size of the rounding error in n_cᵀx − b.
  double violation_tolerance(int c, double b) const;
  // The same for a c whose normal is Σ r_j n_j over the active set (r from directions()).
  double dependent_tolerance(int c, double b) const;
  bool is_equality(int c) const { return c < n_ + m_ && equality_[static_cast<std::size_t>(c)]; }
  bool soft_row(int k) const { return soft_ != nullptr && soft_row_[static_cast<std::size_t>(k)]; }
  double penalty(int k) const { return (*soft_->penalty)(k); }
  std::string name(int c) const;  // "bound x[i]" / "constraint A[k] x", for messages

  Eigen::Ref<const Eigen::VectorXd> transformed_normal(int c);  // L⁻¹n_c, computed on first use
  void load_normal(int c, int side);  // candidate b = side · L⁻¹n_c (+ its slack coordinate)
  void directions();                  // r, w = b − B r (w ⊥ B) for the candidate
  bool dependent() const;             // w ≈ 0: the candidate is a combination of the active normals
  void take_step(double t);           // x += t L⁻ᵀw (and the slacks)
  void add_active(int c, int side, bool equality, double multiplier);  // R ← [R, R r; 0, ‖w‖]
  void set_active_bound(int position, int c, int side);  // active_bound_ at a position
  void drop_active(int position);     // R without a column, Givens rotations of its rows
  void transpose_factor(int from);    // Rt_ rows from.. ← R_ columns from..
  void replace_active(int position);  // the same constraint with its normal for the current slack state
  bool start();                       // equalities and the warm set; false: Infeasible
  void push_candidate(int c, int side, bool equality) {
    const auto i = static_cast<std::size_t>(candidates_++);
    candidate_[i] = c;
    candidate_side_[i] = side;
    candidate_equality_[i] = equality;
  }
  double gram(int c, int d) {         // (L⁻¹n_c)ᵀ(L⁻¹n_d), cached
    const auto at = static_cast<std::size_t>(c) * static_cast<std::size_t>(n_ + m_) + static_cast<std::size_t>(d);
    return gram_epoch_[at] == epoch_ ? gram_[at] : compute_gram(c, d);
  }
  double compute_gram(int c, int d);
  void new_gram_epoch();              // forget the cached inner products (H or A changed)
  bool factor_by_gram(int count);     // R of the candidates by Cholesky of their inner products
  int factor_by_householder(int count, int& dependent_count);  // R by Householder QR; accepted count
  void solve_active_set();            // x, u (and slacks) for the active set as equalities, from v₀
  void refine_active_set(Eigen::Ref<Eigen::VectorXd> minus_slacks);  // one refinement step from the slacks
  bool refine_until_accurate();       // refine on fresh slacks; false: still inaccurate
  // Iterative refinement of the active set's KKT system from its residuals in x-space (the
  // final check, and before infeasibility is declared); drops an inequality whose multiplier it
  // turns negative. False if not applicable (free slacks).
  bool polish();
  // max_j |u_j| ‖n_j‖: the largest force of an active constraint in the stationarity condition,
  // the scale its multipliers' tolerances are relative to (independent of the rows' scales).
  double max_active_force() const;
  // Infeasible with a certificate from r (directions() for c on `side`), or Inaccurate.
  // `conflict`: what the message says of c when certified.
  void certify_infeasible(int c, int side, const char* conflict = "cannot be satisfied together with the active constraints");
  bool restart_with_equalities_only();  // start() again without the warm set
  const Eigen::VectorXd& unconstrained_x();  // x₀ = L⁻ᵀv₀, computed when first needed
  void evaluate_kkt();  // result_.x, y, kkt and objective of the current iterate
  void finish();

  int n_, m_;
  QpSettings settings_;
  const QpProblem* problem_ = nullptr;
  const Softening* soft_ = nullptr;
  int capacity_ = 0;                     // most active constraints: n, or n + m for soft rows

  Eigen::LLT<Eigen::MatrixXd> llt_;      // H = LLᵀ [n × n]
  Eigen::MatrixXd L_inverse_;            // L⁻¹, stored full (zero above the diagonal) for GEMV [n × n]
  Eigen::MatrixXd factored_H_;           // the H that llt_ belongs to [n × n]
  bool factored_ = false;                // llt_ valid for factored_H_
  Eigen::MatrixXd cached_A_;             // the A that row_norm_, At_ belong to [m × n]
  Eigen::MatrixXd At_;                   // Aᵀ: the rows of A contiguous [n × m]
  bool A_cached_ = false;
  bool same_H_ = false, same_A_ = false; // this solve's H, A equal the cached ones (validate)
  bool caches_valid_ = false;            // llt_, L_inverse_, At_ belong to the H, A of the last
                                         // prepare() or solve(): what solve_same_matrices trusts
  Eigen::MatrixXd normals_;              // L⁻¹n_c per column c [n × (n + m)], valid where normal_valid_
  std::vector<char> normal_valid_;       // [n + m], reset when H or A changes
  Eigen::VectorXd normal_norm_;          // ‖L⁻¹n_c‖ [n + m]
  Eigen::VectorXd row_norm_;             // ‖A_k‖ [m]
  // (L⁻¹n_c)ᵀ(L⁻¹n_d) [(n + m)², row c, column d], null if n + m > 512; an entry is valid where
  // its epoch is epoch_. The epochs come from calloc (pages the system zeroes on first touch) and
  // the values are left uninitialised, so that a solver whose cache is never used costs nothing.
  struct FreeDeleter {
    void operator()(void* p) const { std::free(p); }
  };
  std::unique_ptr<double[]> gram_;
  std::unique_ptr<std::uint32_t[], FreeDeleter> gram_epoch_;
  std::size_t gram_size_ = 0;            // (n + m)², 0 without a cache
  std::uint32_t epoch_ = 1;              // advanced whenever H or A changes
  Eigen::VectorXd v_unconstrained_;      // v₀ = −L⁻¹g [n]
  Eigen::VectorXd x_unconstrained_;      // x₀ = −H⁻¹g = L⁻ᵀv₀ [n], valid where x0_current_
  bool x0_current_ = false;
  bool verify_active_ = false;           // the start's active set still to be checked at the first scan
  int refinements_ = 0;                  // refinement steps of the start's solution so far
  Eigen::VectorXd x_;                    // iterate [n]
  Eigen::VectorXd Ax_;                   // A x at the last violation scan [m]
  bool Ax_current_ = false;              // x_ unchanged since Ax_ was computed
  std::vector<char> equality_;           // per bound and row: an equality in this solve [n + m]
  Eigen::VectorXd b_;                    // candidate normal, dense part [n]
  Eigen::VectorXd w_;                    // its part orthogonal to B [n]
  Eigen::VectorXd z_;                    // primal direction L⁻ᵀw [n]
  Eigen::MatrixXd B_;                    // active transformed normals, leading q columns [n × capacity]
  Eigen::MatrixXd R_;                    // leading q × q upper triangular, RᵀR = BᵀB (+ slack part) [capacity²]
  Eigen::MatrixXd Rt_;                   // Rᵀ, lower: column-major solves with Rᵀ are ~3× faster [capacity²]
  Eigen::VectorXd active_bound_;         // side · bound per active position [capacity]
  Eigen::VectorXd r_;                    // coefficients of b on B, leading q [capacity]
  Eigen::VectorXd d1_;                   // R r = R⁻ᵀB'ᵀb, the new column of R on an add [capacity]
  Eigen::VectorXd u_;                    // multipliers of the active set, leading q [capacity]
  Eigen::VectorXd correction_;           // refinement step [capacity]
  Eigen::VectorXd slack_residual_;       // w's slack coordinate per active position [capacity]
  std::vector<int> active_;              // constraint index per active position [capacity]
  std::vector<int> active_side_;         // +1 / −1 per active position [capacity]
  std::vector<char> active_equality_;    // per active position: an equality, never dropped [capacity]
  std::vector<int> active_slack_;        // per active position: soft row with a free slack, or −1 [capacity]
  std::vector<int> state_;               // per constraint: side if active, kRedundant, kSkipped, 0 [n + 2m]
  int q_ = 0;                            // number of active constraints
  double x_norm_ = 0.0;                  // ‖x‖∞ (and slacks) at the last violation check
  // The candidate constraint (load_normal, directions).
  int candidate_constraint_ = -1;        // its index c
  int candidate_sign_ = 0;               // its side
  int candidate_slack_ = -1;             // its slack coordinate, −1 if none
  double candidate_extra_ = 0.0;         // its entry there, 1/√(ηρ)
  double candidate_norm_ = 0.0;          // ‖b‖ with the slack entry
  int candidate_shared_ = -1;            // active position with the same slack coordinate, −1 if none
  double own_residual_ = 0.0;            // w at the candidate's own slack coordinate
  double w_norm2_ = 0.0;                 // ‖w‖² with the slack coordinates
  // Warm start: the candidates and their Householder QR [capacity × (n + m)].
  Eigen::MatrixXd block_;
  Eigen::VectorXd block_norm_;           // [n + m]
  Eigen::VectorXd householder_work_;     // [n + m]
  int candidates_ = 0;                   // listed for start(): equalities, then the warm set
  std::vector<int> candidate_;           // [n + m]
  std::vector<int> candidate_side_;      // [n + m]
  std::vector<char> candidate_equality_; // [n + m]
  std::vector<int> dependent_equalities_;  // [n + m]
  // Soft rows (softened solves only).
  std::vector<char> soft_row_;           // [m]
  std::vector<char> slack_free_;         // [m] slack released (its bound s ≥ 0 inactive)
  std::vector<int> slack_position_;      // [m] active position of the row with that free slack, −1
  Eigen::VectorXd slack_;                // s [m], 0 where held
  Eigen::VectorXd slack_beta_;           // 1/√(ηρ_k) [m]
  int released_active_ = 0;              // active positions with a free slack
  Eigen::VectorXd residual_;             // polish: stationarity residual; certificate: Σ y n [n]
  Eigen::VectorXd polish_work_;          // polish: L⁻¹ times it [n]
  int polish_rounds_ = 0;                // polish() calls of this solve
  bool kkt_evaluated_ = false;           // evaluate_kkt() ran at the current iterate
  int certificate_constraint_ = -1;      // Infeasible: the constraint of the certificate, −1 if none
  int certificate_side_ = 0;
  KktWorkspace kkt_workspace_;
  QpResult result_;
};

}  // namespace stride::solvers::qp
