#include <stride/solvers/nlopt/nlopt_solver.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/QR>
#include <nlopt.h>

#include <stride/platform/stopwatch.hpp>
#include <stride/solvers/nlp_data.hpp>

namespace stride::solvers {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The constraint rows NLopt sees: row k of g with the sign and offset that make it c ≤ 0 / c = 0.
struct Row {
  int index;
  double sign, offset;  // c = sign · (g_index − offset)
};

// Evaluates the Nlp for NLopt, once per point: the objective, constraints and Jacobian of the
// last w are cached (NLopt asks for f and for each constraint block separately at one point).
class Evaluator {
 public:
  Evaluator(ocp::Nlp& nlp, const NlpData& data, nlopt_opt opt) : nlp_(nlp), data_(data), opt_(opt) {
    for (int k = 0; k < data.m; ++k) {
      const double lower = data.g_lower(k), upper = data.g_upper(k);
      if (lower == upper) {
        equalities.push_back({k, 1.0, lower});
      } else {
        if (std::isfinite(upper)) inequalities.push_back({k, 1.0, upper});
        if (std::isfinite(lower)) inequalities.push_back({k, -1.0, lower});
      }
    }
    w_.setConstant(data.n, kNaN);
    gradient_.resize(data.n);
    g_.resize(data.m);
    jacobian_.resize(data.jacobian->size());
  }

  std::vector<Row> equalities, inequalities;
  std::string first_error;

  double scale = 1.0;  // NLopt minimises scale · f (see the header)

  double objective(const double* w, double* gradient) {
    if (!at(w)) return kNaN;
    if (gradient)
      for (int i = 0; i < data_.n; ++i) gradient[i] = scale * gradient_(i);
    return scale * f_;
  }

  /// ∞-norm of ∇f at w (NaN if the Nlp threw).
  double gradient_norm(const double* w) { return at(w) ? gradient_.lpNorm<Eigen::Infinity>() : kNaN; }

  void constraints(const std::vector<Row>& rows, const double* w, double* c, double* gradient) {
    const std::size_t m = rows.size(), n = static_cast<std::size_t>(data_.n);
    if (!at(w)) {
      std::fill(c, c + m, kNaN);
      return;
    }
    for (std::size_t r = 0; r < m; ++r) c[r] = rows[r].sign * (g_(rows[r].index) - rows[r].offset);
    if (!gradient) return;
    std::fill(gradient, gradient + m * n, 0.0);
    // Row k of the Nlp → the NLopt rows made of it (at most two: the sides of a range).
    row_of_.assign(static_cast<std::size_t>(data_.m) * 2, -1);
    for (std::size_t r = 0; r < m; ++r) {
      const std::size_t slot = static_cast<std::size_t>(rows[r].index) * 2;
      row_of_[row_of_[slot] < 0 ? slot : slot + 1] = static_cast<int>(r);
    }
    const ocp::Triplets& J = *data_.jacobian;
    for (int e = 0; e < J.size(); ++e) {
      const auto index = static_cast<std::size_t>(e);
      const std::size_t slot = static_cast<std::size_t>(J.rows[index]) * 2;
      for (std::size_t side = 0; side < 2; ++side)
        if (const int r = row_of_[slot + side]; r >= 0)
          gradient[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(J.cols[index])] +=
              rows[static_cast<std::size_t>(r)].sign * jacobian_(e);
    }
  }

 private:
  // Evaluates at w unless it is the cached point; false (and NLopt stopped) if the Nlp threw.
  bool at(const double* w) {
    if (std::memcmp(w, w_.data(), sizeof(double) * static_cast<std::size_t>(data_.n)) == 0 && valid_) return true;
    std::copy(w, w + data_.n, w_.data());
    valid_ = false;
    try {
      f_ = nlp_.objective(w);
      nlp_.objective_gradient(w, gradient_.data());
      nlp_.constraints(w, g_.data());
      nlp_.jacobian_values(w, jacobian_.data());
      valid_ = true;
    } catch (const std::exception& e) {
      if (first_error.empty()) first_error = e.what();
      nlopt_force_stop(opt_);
    } catch (...) {  // nothing may unwind through NLopt's C frames
      if (first_error.empty()) first_error = "an exception that is not a std::exception";
      nlopt_force_stop(opt_);
    }
    return valid_;
  }

  ocp::Nlp& nlp_;
  const NlpData& data_;
  nlopt_opt opt_;
  Eigen::VectorXd w_, gradient_, g_, jacobian_;
  double f_ = kNaN;
  bool valid_ = false;
  std::vector<int> row_of_;
};

double objective_callback(unsigned, const double* w, double* gradient, void* data) {
  return static_cast<Evaluator*>(data)->objective(w, gradient);
}
void equality_callback(unsigned, double* c, unsigned, const double* w, double* gradient, void* data) {
  Evaluator& e = *static_cast<Evaluator*>(data);
  e.constraints(e.equalities, w, c, gradient);
}
void inequality_callback(unsigned, double* c, unsigned, const double* w, double* gradient, void* data) {
  Evaluator& e = *static_cast<Evaluator*>(data);
  e.constraints(e.inequalities, w, c, gradient);
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

nlopt_algorithm algorithm_of(const std::string& name) {
  if (name == "slsqp") return NLOPT_LD_SLSQP;
  if (name == "mma") return NLOPT_LD_MMA;
  return NLOPT_LD_CCSAQ;
}

// Multipliers by least squares on the stationarity over what is active at w (see the header).
void estimate_multipliers(ocp::Nlp& nlp, const NlpData& d, double tolerance, NlpResult& r) {
  Eigen::VectorXd gradient(d.n), g(d.m), values(d.jacobian->size());
  try {
    nlp.objective_gradient(r.w.data(), gradient.data());
    nlp.constraints(r.w.data(), g.data());
    nlp.jacobian_values(r.w.data(), values.data());
  } catch (...) {
    return;
  }
  const auto near = [&](double value, double bound) {
    return std::isfinite(bound) && std::abs(value - bound) <= tolerance * (1.0 + std::abs(bound));
  };
  std::vector<int> active;  // rows of g with a multiplier
  for (int k = 0; k < d.m; ++k)
    if (d.g_lower(k) == d.g_upper(k) || near(g(k), d.g_lower(k)) || near(g(k), d.g_upper(k))) active.push_back(k);
  std::vector<int> free;  // variables off their bounds: their stationarity rows fix λ
  for (int i = 0; i < d.n; ++i)
    if (!near(r.w(i), d.w_lower(i)) && !near(r.w(i), d.w_upper(i))) free.push_back(i);
  std::vector<int> column(static_cast<std::size_t>(d.m), -1), row(static_cast<std::size_t>(d.n), -1);
  for (std::size_t a = 0; a < active.size(); ++a) column[static_cast<std::size_t>(active[a])] = static_cast<int>(a);
  for (std::size_t f = 0; f < free.size(); ++f) row[static_cast<std::size_t>(free[f])] = static_cast<int>(f);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(free.size()), static_cast<Eigen::Index>(active.size()));
  Eigen::VectorXd b(static_cast<Eigen::Index>(free.size()));
  for (std::size_t f = 0; f < free.size(); ++f) b(static_cast<Eigen::Index>(f)) = -gradient(free[f]);
  const ocp::Triplets& J = *d.jacobian;
  for (int e = 0; e < J.size(); ++e) {
    const auto index = static_cast<std::size_t>(e);
    const int a = column[static_cast<std::size_t>(J.rows[index])], f = row[static_cast<std::size_t>(J.cols[index])];
    if (a >= 0 && f >= 0) A(f, a) += values(e);
  }
  r.lambda.setZero(d.m);
  if (!active.empty() && !free.empty()) {
    const Eigen::VectorXd lambda = A.colPivHouseholderQr().solve(b);
    for (std::size_t a = 0; a < active.size(); ++a) r.lambda(active[a]) = lambda(static_cast<Eigen::Index>(a));
  }
  // The bound multipliers take what is left in the rows of the variables at their bounds.
  Eigen::VectorXd stationarity = gradient;
  for (int e = 0; e < J.size(); ++e) {
    const auto index = static_cast<std::size_t>(e);
    stationarity(J.cols[index]) += values(e) * r.lambda(J.rows[index]);
  }
  r.z_lower.setZero(d.n);
  r.z_upper.setZero(d.n);
  for (int i = 0; i < d.n; ++i) {
    if (row[static_cast<std::size_t>(i)] >= 0) continue;
    if (near(r.w(i), d.w_lower(i))) r.z_lower(i) = std::max(stationarity(i), 0.0);
    if (near(r.w(i), d.w_upper(i))) r.z_upper(i) = std::max(-stationarity(i), 0.0);
  }
}

}  // namespace

NloptOptions& NloptOptions::set(std::string_view name, double value) {
  const auto require = [&](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument("NLopt option " + std::string(name) + " = " + number_text(value) + ": " + what);
  };
  if (name == "ftol_rel") {
    require(value >= 0.0 && std::isfinite(value), "needs a finite value >= 0");
    ftol_rel = value;
  } else if (name == "ftol_abs") {
    require(value >= 0.0 && std::isfinite(value), "needs a finite value >= 0");
    ftol_abs = value;
  } else if (name == "xtol_rel") {
    require(value >= 0.0 && std::isfinite(value), "needs a finite value >= 0");
    xtol_rel = value;
  } else if (name == "constraint_tolerance") {
    require(value > 0.0 && std::isfinite(value), "needs a finite value > 0");
    constraint_tolerance = value;
  } else if (name == "max_evaluations") {
    require(value >= 0.0 && value == std::floor(value) && value <= 1e9, "needs a whole number >= 0");
    max_evaluations = static_cast<int>(value);
  } else if (name == "max_time_s") {
    require(value >= 0.0 && std::isfinite(value), "needs a finite value >= 0");
    max_time_s = value;
  } else if (name == "dual_tolerance") {
    require(value > 0.0 && std::isfinite(value), "needs a finite value > 0");
    dual_tolerance = value;
  } else if (name == "restarts") {
    require(value >= 0.0 && value == std::floor(value) && value <= 1000, "needs a whole number from 0 to 1000");
    restarts = static_cast<int>(value);
  } else if (name == "active_tolerance") {
    require(value > 0.0 && std::isfinite(value), "needs a finite value > 0");
    active_tolerance = value;
  } else if (name == "algorithm") {
    throw std::invalid_argument("NLopt option algorithm: needs slsqp, mma or ccsaq, not a number");
  } else {
    throw std::invalid_argument("unknown NLopt option '" + std::string(name) + "' (expected one of: " +
                                std::string(names) + ")");
  }
  return *this;
}

NloptOptions& NloptOptions::set(std::string_view name, std::string_view value) {
  if (name == "algorithm") {
    if (value != "slsqp" && value != "mma" && value != "ccsaq")
      throw std::invalid_argument("NLopt option algorithm = '" + std::string(value) + "': expected slsqp, mma or ccsaq");
    algorithm = std::string(value);
    return *this;
  }
  const std::string text(value);
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    if (std::string(names).find(std::string(name)) == std::string::npos || name.empty())
      throw std::invalid_argument("unknown NLopt option '" + std::string(name) + "' (expected one of: " +
                                  std::string(names) + ")");
    throw std::invalid_argument("NLopt option " + std::string(name) + " = '" + text + "': expected a number");
  }
  return set(name, number);
}

NlpResult NloptSolver::solve(ocp::Nlp& nlp) {
  const platform::Stopwatch stopwatch;
  NlpResult result;
  result.primal_infeasibility = result.dual_infeasibility = result.kkt_inf = kNaN;
  std::string prefix = "NLopt " + options_.algorithm;
  const auto finish = [&]() -> NlpResult {
    result.time_ms = stopwatch.elapsed_ms();
    result.compile_ms = stopwatch.compile_ms();
    return std::move(result);
  };
  const auto invalid = [&](const std::string& why) {
    result.status = SolveStatus::InvalidInput;
    result.solver_status = "INVALID_ARGS";
    result.message = prefix + ": " + why;
    return finish();
  };
  NlpData data;
  try {
    prefix += " on " + nlp.name();
    if (std::string why = read_nlp_data(nlp, data); !why.empty()) return invalid(why);
  } catch (const std::exception& e) {
    return invalid(std::string("reading the problem data threw: ") + e.what());
  }
  result.w = data.w_start;
  result.lambda.setZero(data.m);
  result.z_lower.setZero(data.n);
  result.z_upper.setZero(data.n);
  if (std::string e = check_nlp_data(data); !e.empty()) return invalid(e);
  if (options_.algorithm != "slsqp" && options_.algorithm != "mma" && options_.algorithm != "ccsaq")
    return invalid("algorithm '" + options_.algorithm + "': expected slsqp, mma or ccsaq");
  if (data.n == 0) return invalid("the problem has no variables");

  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(nlopt_create(algorithm_of(options_.algorithm), static_cast<unsigned>(data.n)));
  if (!opt) return invalid("nlopt_create failed");
  Evaluator evaluator(nlp, data, opt.get());
  if (!evaluator.equalities.empty() && options_.algorithm != "slsqp")
    return invalid(std::to_string(evaluator.equalities.size()) + " equality constraints: " + options_.algorithm +
                   " takes inequalities only (use slsqp)");
  nlopt_set_lower_bounds(opt.get(), data.w_lower.data());
  nlopt_set_upper_bounds(opt.get(), data.w_upper.data());
  nlopt_set_min_objective(opt.get(), objective_callback, &evaluator);
  const std::vector<double> eq_tol(evaluator.equalities.size(), options_.constraint_tolerance),
      in_tol(evaluator.inequalities.size(), options_.constraint_tolerance);
  if (!evaluator.equalities.empty())
    nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(eq_tol.size()), equality_callback, &evaluator,
                                   eq_tol.data());
  if (!evaluator.inequalities.empty())
    nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(in_tol.size()), inequality_callback, &evaluator,
                                     in_tol.data());
  nlopt_set_ftol_rel(opt.get(), options_.ftol_rel);
  nlopt_set_ftol_abs(opt.get(), options_.ftol_abs);
  nlopt_set_xtol_rel(opt.get(), options_.xtol_rel);
  nlopt_set_maxeval(opt.get(), options_.max_evaluations);

  // NLopt wants the start inside the bounds. The objective is scaled so that its gradient
  // there is at most 100 (Ipopt's nlp_scaling_max_gradient): SLSQP's line search and BFGS
  // start are not scale-free.
  Eigen::VectorXd w = data.w_start.cwiseMax(data.w_lower).cwiseMin(data.w_upper);
  if (const double norm = evaluator.gradient_norm(w.data()); norm > 100.0) evaluator.scale = 100.0 / norm;
  // SLSQP may stop on a small change of f while its BFGS matrix has gone stale: restarted from
  // its point (a fresh BFGS matrix) while the KKT conditions do not hold and f still falls. The
  // best converged round is the result; a later round that fails does not replace it.
  const auto converged = [](nlopt_result c) {
    return c == NLOPT_SUCCESS || c == NLOPT_STOPVAL_REACHED || c == NLOPT_FTOL_REACHED || c == NLOPT_XTOL_REACHED ||
           c == NLOPT_ROUNDOFF_LIMITED;
  };
  nlopt_result code = NLOPT_FAILURE;
  bool stationary = false, have_best = false;
  int evaluations = 0;
  for (int round = 0; round <= options_.restarts; ++round) {
    if (options_.max_time_s > 0.0) {
      const double left = options_.max_time_s - 1e-3 * stopwatch.elapsed_ms();
      if (round > 0 && left <= 0.0) break;
      nlopt_set_maxtime(opt.get(), std::max(left, 1e-6));
    }
    double f = kNaN;
    const nlopt_result round_code = nlopt_optimize(opt.get(), w.data(), &f);
    evaluations += nlopt_get_numevals(opt.get());
    if (!converged(round_code)) {
      if (!have_best) {  // the outcome is this round's
        code = round_code;
        result.w = w;
        result.objective = f / evaluator.scale;
      }
      break;
    }
    NlpResult candidate = result;
    candidate.w = w;
    candidate.objective = f / evaluator.scale;
    estimate_multipliers(nlp, data, options_.active_tolerance, candidate);
    compute_kkt_residuals(nlp, data, candidate);
    const bool improved = !have_best || candidate.objective < result.objective;
    if (improved) {
      result = std::move(candidate);
      code = round_code;
      have_best = true;
      // Stationary with multipliers of the right sign (kkt_inf holds complementarity and signs).
      stationary = result.kkt_inf <= options_.dual_tolerance * std::max(1.0, evaluator.gradient_norm(w.data()));
    }
    if (!improved || stationary) break;
    if (options_.max_evaluations > 0) {
      if (evaluations >= options_.max_evaluations) break;
      nlopt_set_maxeval(opt.get(), options_.max_evaluations - evaluations);
    }
  }
  result.solver_status = nlopt_result_to_string(code);
  result.iterations = evaluations;
  const bool feasible = result.primal_infeasibility <= options_.constraint_tolerance;
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED:
    case NLOPT_ROUNDOFF_LIMITED:
      result.status = !feasible ? SolveStatus::NumericalFailure
                      : stationary && code != NLOPT_ROUNDOFF_LIMITED ? SolveStatus::Solved
                                                                     : SolveStatus::SolvedAcceptable;
      break;
    case NLOPT_MAXEVAL_REACHED: result.status = SolveStatus::IterationLimit; break;
    case NLOPT_MAXTIME_REACHED: result.status = SolveStatus::TimeLimit; break;
    case NLOPT_FORCED_STOP:
      result.status = evaluator.first_error.empty() ? SolveStatus::UserStop : SolveStatus::EvaluationError;
      break;
    case NLOPT_INVALID_ARGS: result.status = SolveStatus::InvalidInput; break;
    default: result.status = SolveStatus::NumericalFailure; break;
  }
  if (result.status != SolveStatus::Solved) {
    std::string message = prefix + ": stopped with " + result.solver_status;
    if (!evaluator.first_error.empty()) message += "; an evaluation failed: " + evaluator.first_error;
    if (feasible && !stationary && std::isfinite(result.kkt_inf))
      message += "; the point is not a KKT point: kkt_inf " + number_text(result.kkt_inf) + " (dual_tolerance " +
                 number_text(options_.dual_tolerance) + " relative to ‖∇f‖∞)";
    if (!feasible && std::isfinite(result.primal_infeasibility))
      message += "; the point violates the constraints by " + number_text(result.primal_infeasibility) +
                 " (constraint_tolerance " + number_text(options_.constraint_tolerance) + ")";
    if (const char* why = nlopt_get_errmsg(opt.get())) message += std::string("; NLopt said: ") + why;
    result.message = std::move(message);
  }
  return finish();
}

}  // namespace stride::solvers
