#pragma once
// ℓ1 soft constraints for the dense QP, so that a closed MPC loop survives a sample whose QP is
// infeasible. Row k, when soft, gets a slack s_k:
//
//   min ½ xᵀHx + gᵀx + Σ_soft ρ_k (s_k + ½ η s_k²)
//   s.t. lb ≤ x ≤ ub                              (bounds stay hard)
//        lbA_k − s_k ≤ A_k x ≤ ubA_k + s_k, s_k ≥ 0  (soft rows; hard rows keep s_k = 0)
//
// ρ_k s_k is the exact ℓ1 penalty: for ρ_k larger than the row's multiplier |y_k| in the hard
// solution, the soft solution is the hard one with s = 0 (Fletcher, "Practical Methods of
// Optimization", 2nd ed., §14.3). The quadratic term ½ η ρ_k s_k² makes the problem strictly
// convex (the dual method needs that); it only acts where a row is violated, and there it
// changes the marginal cost ρ_k(1 + η s_k) by the relative amount η s_k (η = 1e-6: 1e-6 per
// unit of violation). At the solution s_k = max(0, lbA_k − A_k x, A_k x − ubA_k).
//
// The slacks are not extra columns of a dense QP: DenseQpSolver keeps each as one coordinate of
// its own while the row is active with s_k > 0, and otherwise holds s_k = 0 implicitly (the
// row then acts as a hard row whose multiplier may not exceed ρ_k), so the work per step is that
// of the hard problem plus O(active rows).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <stride/solvers/qp/dense_qp.hpp>

namespace stride::solvers::qp {

/// Settings; validated by the SoftConstraintQpSolver constructor (std::invalid_argument naming
/// the field).
struct SoftConstraintSettings {
  double penalty = 1e4;         // ρ for every soft row (per-row values: SoftConstraintQpSolver::set_penalties); > 0
  double regularization = 1e-6; // η in ρ (s + ½ η s²); in (0, 1)
  QpSettings qp;                // the dense solver's settings
};

/// The working set of a softened solve, a warm start for the next one.
struct SoftWorkingSet {
  WorkingSet active;                  // sides of the bounds and rows, as DenseQpSolver reports them
  std::vector<std::uint8_t> softened; // [m] 1 where the row was active with s > 0 (its slack free)
};

/// A softened solve's result. For a status other than Solved, the vectors are the last iterate.
struct SoftQpResult {
  QpStatus status = QpStatus::InvalidInput;
  std::string message;               // Solved: empty, or which rows were softened; otherwise why
  Eigen::VectorXd x;                 // [n]
  Eigen::VectorXd y_bounds;          // [n] multipliers, convention of dense_qp.hpp
  Eigen::VectorXd y_constraints;     // [m] of the rows (|y_k| ≤ ρ_k (1 + η s_k) for a soft row)
  Eigen::VectorXd slack;             // s [m], 0 for hard rows
  Eigen::VectorXd slack_multipliers; // [m] multiplier of s_k ≥ 0: ρ_k(1 + η s_k) − |y_k| ≥ 0, 0 for hard rows
  bool softened = false;             // some row is violated (s_k > 0)
  std::vector<int> violated_rows;    // the rows with s_k > 0, ascending
  double max_violation = 0.0;        // max_k s_k
  double objective = 0.0;            // ½ xᵀHx + gᵀx + Σ ρ_k (s_k + ½ η s_k²)
  int iterations = 0;
  SoftWorkingSet working_set;
  // Residuals of the softened problem's KKT conditions (stationarity in x and s, primal
  // feasibility of bounds, hard rows, soft rows with their slacks and s ≥ 0, complementarity,
  // dual signs), each relative as in KktResiduals::max_scaled().
  double kkt_max_scaled = 0.0;
};

/// Solves softened QPs of one size (n variables, m rows). All workspace is sized in the
/// constructor; a solve of a valid problem of that size does not allocate. Not thread-safe.
class SoftConstraintQpSolver {
 public:
  SoftConstraintQpSolver(int n, int m, SoftConstraintSettings settings = {});

  /// Per-row penalties ρ [m]: a finite value > 0 makes the row soft, +inf keeps it hard.
  /// Replaces the uniform settings.penalty; std::invalid_argument naming a bad entry.
  void set_penalties(const Eigen::VectorXd& penalties);
  /// Which rows are soft [m] (1: soft with the current penalty, 0: hard).
  void set_soft_rows(const std::vector<std::uint8_t>& soft);

  /// Solves `problem` softened; from `warm_start` (a previous softened solve's set) if non-null.
  /// The result lives in the solver and is overwritten by the next solve.
  const SoftQpResult& solve(const QpProblem& problem, const SoftWorkingSet* warm_start = nullptr);
  /// The same from a hard solve's working set (all slacks start held at 0).
  const SoftQpResult& solve(const QpProblem& problem, const WorkingSet* warm_start);

  /// DenseQpSolver::prepare for the softened problem's H and A.
  bool prepare(const QpProblem& problem) { return solver_.prepare(problem); }
  const Eigen::VectorXd& penalties() const { return penalty_; }
  int n() const { return solver_.n(); }
  int m() const { return solver_.m(); }

 private:
  const SoftQpResult& solve_impl(const QpProblem& problem, const WorkingSet* active,
                                 const std::vector<std::uint8_t>* softened);
  void softened_kkt(const QpProblem& problem);

  SoftConstraintSettings settings_;
  DenseQpSolver solver_;
  Eigen::VectorXd penalty_;  // ρ [m], +inf: hard
  Eigen::VectorXd scratch_;  // [n]
  Eigen::VectorXd row_values_;  // A x [m]
  SoftQpResult result_;
};

}  // namespace stride::solvers::qp
