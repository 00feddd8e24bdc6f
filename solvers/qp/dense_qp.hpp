#pragma once
// Dense strictly convex QP, the dual active-set method of Goldfarb & Idnani (1983):
//
//   min ½ xᵀHx + gᵀx   s.t.   lb ≤ x ≤ ub,   lbA ≤ A x ≤ ubA        (H ≻ 0)
//
// H = LLᵀ once per distinct H (reused while H is unchanged); the active constraints' normals N are kept as Jᵀ N = [R; 0] with
// J = L⁻ᵀ Q, updated by Givens rotations when a constraint is added or dropped (no
// refactorisation per working-set change). Bounds are constraints with unit normals: their
// transformed normal is a row of J, no dense row is formed. A two-sided constraint is one
// constraint, active at its lower or upper side; lb == ub makes it an equality, always active.
//
// Multiplier convention (one signed vector per kind, used by kkt.hpp as well):
//   H x + g − y_bounds − Aᵀ y_constraints = 0,
//   y ≥ 0 when active at the lower side, y ≤ 0 at the upper side, 0 when inactive,
//   any sign for an equality (lb == ub).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "solvers/qp/kkt.hpp"
#include "solvers/qp/problem.hpp"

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
  Solved,          // KKT point within the tolerances
  Infeasible,      // a violated constraint cannot be added: no primal step, no dual step
  NotConvex,       // the Cholesky factorisation of H failed (H not numerically positive definite)
  IterationLimit,  // max_iterations dual steps without reaching optimality
  InvalidInput,    // wrong sizes, NaN/inf in H, g, A, NaN in bounds, lb > ub, bad warm start
};

/// "solved", "infeasible", ...
const char* to_string(QpStatus status);

/// Settings; validated by the DenseQpSolver constructor (std::invalid_argument naming the field).
struct QpSettings {
  int max_iterations = 1000;          // dual steps (adds + drops) per solve, >= 1
  double tolerance = 1e-10;           // a constraint nᵀx ≥ b is violated when its residual exceeds
                                      // tolerance · (1 + |b| + ‖n‖₂ ‖x‖∞); in (0, 1)
  double dependency_tolerance = 1e-10;  // a normal n is linearly dependent on the active ones
                                        // when ‖J₂ᵀn‖ ≤ this · ‖Jᵀn‖; in (0, 1)
  double convexity_tolerance = 1e-14;   // NotConvex when min L_ii² < this · max H_ii; in [0, 1)
  double symmetry_tolerance = 1e-12;    // InvalidInput when |H_ij − H_ji| > this · max |H|; >= 0
};

/// Everything a solve returns. For a status other than Solved, x and the multipliers are the
/// last iterate (not a solution); for InvalidInput they are zero.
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
  KktResiduals kkt;
};

/// Solves QPs of one size (n variables, m general constraints). The workspaces are sized in the
/// constructor; a solve of a valid problem of that size does not allocate. Not thread-safe: one
/// solver per thread.
class DenseQpSolver {
 public:
  DenseQpSolver(int n, int m, QpSettings settings = {});

  /// Solves `problem`; from `warm_start` (a working set of a previous solve) if non-null. The
  /// result lives in the solver and is overwritten by the next solve.
  const QpResult& solve(const QpProblem& problem, const WorkingSet* warm_start = nullptr);

  int n() const { return n_; }
  int m() const { return m_; }
  const QpSettings& settings() const { return settings_; }

 private:
  bool validate(const QpProblem& problem, const WorkingSet* warm_start);
  void fail(QpStatus status, std::string message);
  // Constraint c: 0..n−1 the bounds x_c, n..n+m−1 the rows A_(c−n). side: +1 lower, −1 upper;
  // the constraint in the method's form is side · (value − bound) ≥ 0.
  double value(int c) const;
  double bound(int c, int side) const;
  double slack(int c, int side) const { return side * (value(c) - bound(c, side)); }
  double normal_norm(int c) const;
  // The residual above which constraint c is violated: tolerance · (1 + |b| + ‖n_c‖ ‖x‖∞), the
  // size of the rounding error in n_cᵀx − b.
  double violation_tolerance(int c, double b) const;
  // The same for a c whose normal is Σ r_j n_j over the active set (r from step_directions).
  double dependent_tolerance(int c, double b) const;
  void transformed_normal(int c, int side);    // d = Jᵀ n
  void step_directions();                      // z = J₂ d₂, r = R⁻¹ d₁ from d
  bool dependent() const;                      // n is (numerically) a combination of N's columns
  bool is_equality(int c) const;
  std::string name(int c) const;               // "bound x[i]" / "constraint A[k] x", for messages
  void add_as_equality(int c, int side, bool equality);  // full step of either sign, then add
  void add_active(int c, int side, bool equality, double multiplier);  // QR update from d
  void drop_active(int position);              // QR downdate
  void restart();                              // x = −H⁻¹g, J = L⁻ᵀ, empty active set
  bool add_equalities();                       // false: Infeasible set
  bool add_warm_start();                       // false: the warm set had wrong-sign entries
  void finish();

  int n_, m_;
  QpSettings settings_;
  const QpProblem* problem_ = nullptr;

  Eigen::LLT<Eigen::MatrixXd> llt_;  // H = LLᵀ [n × n]
  Eigen::MatrixXd J0_;               // L⁻ᵀ [n × n]
  Eigen::MatrixXd factored_H_;       // the H that llt_ and J0_ belong to [n × n]
  bool factored_ = false;            // llt_, J0_ valid for factored_H_
  bool transposed_ = false;          // At_, row_norm_ valid for the last A
  Eigen::MatrixXd J_;                // L⁻ᵀ Q [n × n]
  Eigen::MatrixXd R_;                // leading q × q block upper triangular [n × n]
  Eigen::MatrixXd At_;               // Aᵀ, for contiguous rows of A [n × m]
  Eigen::VectorXd x_unconstrained_;  // −H⁻¹g [n]
  Eigen::VectorXd x_;                // iterate [n]
  Eigen::VectorXd d_;                // Jᵀ n⁺ [n]
  Eigen::VectorXd z_;                // primal direction J₂ J₂ᵀ n⁺ [n]
  Eigen::VectorXd r_;                // dual direction R⁻¹ J₁ᵀ n⁺, leading q [n]
  Eigen::VectorXd u_;                // multipliers of the active set, leading q [n]
  Eigen::VectorXd row_norm_;         // ‖A_k‖ [m]
  Eigen::VectorXd scratch_;          // [n] for the KKT residuals
  std::vector<int> active_;          // constraint index per active position [n]
  std::vector<int> active_side_;     // +1 / −1 per active position [n]
  std::vector<char> active_equality_;  // per active position: an equality, never dropped [n]
  std::vector<int> state_;           // per constraint: side if active, 2 if a redundant equality, 0 [n + m]
  std::vector<int> warm_;            // per constraint: warm-start side still to add, 0 if none [n + m]
  int q_ = 0;                        // number of active constraints
  double x_norm_ = 0.0;              // ‖x‖∞ at the last violation check
  QpResult result_;
};

}  // namespace stride::solvers::qp
