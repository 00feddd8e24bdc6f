#pragma once
// What an NLP solver returns, whichever one ran (solvers/ipopt, solvers/sqp). Multipliers use
// Ipopt's convention for the Lagrangian L = σ f + λᵀg − z_lowerᵀ(w − w_lower) + z_upperᵀ(w − w_upper)
// … written as ∇f + ∂gᵀλ − z_lower + z_upper = 0 at a KKT point, z_lower, z_upper ≥ 0.
#include <string>

#include <Eigen/Core>

#include <stride/solvers/status.hpp>

namespace stride::solvers {

struct NlpResult {
  SolveStatus status = SolveStatus::InvalidInput;
  std::string solver_status;  // the solver's own name for it, e.g. Ipopt's "Solve_Succeeded"
  std::string message;        // why, for any status but Solved; names the failing evaluation
  Eigen::VectorXd w;          // primal solution (or last iterate) [n_variables]
  Eigen::VectorXd lambda;     // constraint multipliers [n_constraints]
  Eigen::VectorXd z_lower;    // bound multipliers ≥ 0 [n_variables]
  Eigen::VectorXd z_upper;    // [n_variables]
  double objective = 0.0;
  int iterations = 0;
  double primal_infeasibility = 0.0;  // max constraint / bound violation (unscaled)
  double dual_infeasibility = 0.0;    // ‖∇f + ∂gᵀλ − z_lower + z_upper‖∞ (unscaled)
  double kkt_inf = 0.0;               // max of the two and the complementarity
  double time_ms = 0.0;               // wall time of the solve, JIT compiles left out
  double compile_ms = 0.0;            // JIT compile time during the solve (not in time_ms)
};

/// A primal-dual starting point (in MPC: the previous solution, shifted by one sample).
struct NlpWarmStart {
  Eigen::VectorXd w, lambda, z_lower, z_upper;
};

}  // namespace stride::solvers
