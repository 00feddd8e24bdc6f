#pragma once
// What an NLP backend (solvers/ipopt, solvers/nlopt) reads of an ocp::Nlp once per solve, the
// checks of that data before a solve, and the KKT residuals of a primal-dual point by the
// definitions of solvers/nlp_result.hpp — one implementation for every backend.
#include <string>

#include <Eigen/Core>

#include <stride/ocp/nlp.hpp>
#include <stride/solvers/nlp_result.hpp>

namespace stride::solvers {

struct NlpData {
  int n = 0, m = 0;
  Eigen::VectorXd w_lower, w_upper, g_lower, g_upper, w_start;
  const ocp::Triplets* jacobian = nullptr;
  const ocp::Triplets* hessian = nullptr;  // null unless the exact Hessian is used
};

/// Sizes, bounds, initial guess and the Jacobian's pattern (not the Hessian's). Returns why the
/// sizes are impossible, or ""; the Nlp's own exceptions pass through.
std::string read_nlp_data(ocp::Nlp& nlp, NlpData& data);

/// "" if the data are fine, else what is wrong: bounds (NaN, lower > upper), a non-finite
/// initial guess, a sparsity index out of range (the Hessian's above the diagonal), naming the
/// field and index.
std::string check_nlp_data(const NlpData& data);

/// Sets r's primal/dual infeasibility and kkt_inf at r.w, r.lambda, r.z_lower, r.z_upper
/// (unscaled): complementarity per finite bound side as multiplier × distance, a multiplier on
/// an infinite side as itself, Ipopt's sign for λ (< 0 at an active lower side). A fixed
/// variable's bound multipliers are set from the stationarity residual. Leaves them NaN if an
/// evaluation throws.
void compute_kkt_residuals(ocp::Nlp& nlp, const NlpData& data, NlpResult& r);

/// A double with 17 significant digits, for messages.
std::string number_text(double value);

}  // namespace stride::solvers
