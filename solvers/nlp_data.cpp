#include <stride/solvers/nlp_data.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stride::solvers {

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string read_nlp_data(ocp::Nlp& nlp, NlpData& data) {
  data.n = nlp.n_variables();
  data.m = nlp.n_constraints();
  if (data.n < 0 || data.m < 0)
    return "n_variables() = " + std::to_string(data.n) + ", n_constraints() = " + std::to_string(data.m);
  data.w_lower.resize(data.n);
  data.w_upper.resize(data.n);
  data.g_lower.resize(data.m);
  data.g_upper.resize(data.m);
  data.w_start.resize(data.n);
  nlp.variable_bounds(data.w_lower.data(), data.w_upper.data());
  nlp.constraint_bounds(data.g_lower.data(), data.g_upper.data());
  nlp.initial_guess(data.w_start.data());
  data.jacobian = &nlp.jacobian_pattern();
  data.hessian = nullptr;
  return {};
}

std::string check_nlp_data(const NlpData& d) {
  for (int i = 0; i < d.n; ++i) {
    if (std::isnan(d.w_lower(i)) || std::isnan(d.w_upper(i)) || d.w_lower(i) > d.w_upper(i))
      return "variable bounds of w[" + std::to_string(i) + "]: [" + number_text(d.w_lower(i)) +
             ", " + number_text(d.w_upper(i)) + "] (needs lower <= upper, no NaN)";
  }
  for (int k = 0; k < d.m; ++k) {
    if (std::isnan(d.g_lower(k)) || std::isnan(d.g_upper(k)) || d.g_lower(k) > d.g_upper(k))
      return "constraint bounds of g[" + std::to_string(k) + "]: [" + number_text(d.g_lower(k)) +
             ", " + number_text(d.g_upper(k)) + "] (needs lower <= upper, no NaN)";
  }
  for (int i = 0; i < d.n; ++i) {
    if (!std::isfinite(d.w_start(i)))
      return "initial guess w[" + std::to_string(i) + "] = " + number_text(d.w_start(i)) +
             " is not finite";
  }
  const auto check_pattern = [](const char* what, const ocp::Triplets& t, int rows, int cols,
                                bool lower) -> std::string {
    if (t.rows.size() != t.cols.size())
      return std::string(what) + ": " + std::to_string(t.rows.size()) + " row indices but " +
             std::to_string(t.cols.size()) + " column indices";
    for (int e = 0; e < t.size(); ++e) {
      const int r = t.rows[static_cast<std::size_t>(e)], c = t.cols[static_cast<std::size_t>(e)];
      if (r < 0 || r >= rows || c < 0 || c >= cols)
        return std::string(what) + ": entry " + std::to_string(e) + " at (" + std::to_string(r) +
               ", " + std::to_string(c) + ") is outside " + std::to_string(rows) + " × " +
               std::to_string(cols);
      if (lower && r < c)
        return std::string(what) + ": entry " + std::to_string(e) + " at (" + std::to_string(r) +
               ", " + std::to_string(c) +
               ") is above the diagonal (the lower triangle is needed: row >= col)";
    }
    return {};
  };
  if (std::string e = check_pattern("jacobian_pattern", *d.jacobian, d.m, d.n, false); !e.empty())
    return e;
  if (d.hessian) return check_pattern("hessian_pattern", *d.hessian, d.n, d.n, true);
  return {};
}

namespace {

// Multiplier of one side of a bound times its distance; a multiplier on a missing side counts
// as itself (it should be zero).
double complementarity(double multiplier, double distance) {
  if (!(multiplier > 0.0)) return 0.0;
  return std::isfinite(distance) ? multiplier * std::abs(distance) : multiplier;
}

}  // namespace

void compute_kkt_residuals(ocp::Nlp& nlp, const NlpData& d, NlpResult& r) {
  Eigen::VectorXd gradient(d.n), g(d.m), jacobian(d.jacobian->size());
  try {
    nlp.objective_gradient(r.w.data(), gradient.data());
    nlp.constraints(r.w.data(), g.data());
    nlp.jacobian_values(r.w.data(), jacobian.data());
  } catch (...) {
    return;
  }
  Eigen::VectorXd stationarity = gradient;  // ∇f + ∂gᵀλ
  for (int e = 0; e < d.jacobian->size(); ++e) {
    const auto index = static_cast<std::size_t>(e);
    stationarity(d.jacobian->cols[index]) += jacobian(e) * r.lambda(d.jacobian->rows[index]);
  }
  for (int i = 0; i < d.n; ++i) {
    if (d.w_lower(i) == d.w_upper(i)) {
      r.z_lower(i) = std::max(stationarity(i), 0.0);
      r.z_upper(i) = std::max(-stationarity(i), 0.0);
    }
  }
  r.dual_infeasibility =
      d.n > 0 ? (stationarity - r.z_lower + r.z_upper).lpNorm<Eigen::Infinity>() : 0.0;

  double primal = 0.0, compl_max = 0.0;
  for (int i = 0; i < d.n; ++i) {
    primal = std::max({primal, d.w_lower(i) - r.w(i), r.w(i) - d.w_upper(i)});
    if (d.w_lower(i) == d.w_upper(i)) continue;
    compl_max = std::max({compl_max, complementarity(r.z_lower(i), r.w(i) - d.w_lower(i)),
                          complementarity(r.z_upper(i), d.w_upper(i) - r.w(i))});
  }
  for (int k = 0; k < d.m; ++k) {
    primal = std::max({primal, d.g_lower(k) - g(k), g(k) - d.g_upper(k)});
    if (d.g_lower(k) == d.g_upper(k)) continue;
    // Ipopt's sign: λ < 0 at an active lower side, λ > 0 at an active upper side.
    compl_max = std::max({compl_max, complementarity(-r.lambda(k), g(k) - d.g_lower(k)),
                          complementarity(r.lambda(k), d.g_upper(k) - g(k))});
  }
  r.primal_infeasibility = primal;
  r.kkt_inf = std::max({primal, r.dual_infeasibility, compl_max});
}

}  // namespace stride::solvers
