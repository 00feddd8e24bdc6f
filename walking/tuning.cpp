#include <stride/walking/tuning.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include <nlopt.h>

#include <stride/walking/scenario_error.hpp>

namespace stride::walking {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// [0, 1] → the parameter's range (clamped: the log map may land an ulp outside it).
double value_of(const TuningParameter& p, double unit) {
  const double v = p.log ? std::pow(10.0, std::log10(p.low) + unit * (std::log10(p.high) - std::log10(p.low)))
                         : p.low + unit * (p.high - p.low);
  return std::clamp(v, p.low, p.high);
}

struct Search {
  const std::filesystem::path& scenario;
  const std::vector<ScenarioOverride>& fixed;
  const std::vector<TuningParameter>& parameters;
  TuningMetric metric;
  const std::function<void(int, const TuningEvaluation&)>& progress;
  nlopt_opt opt = nullptr;
  TuningResult result;
  double penalty = kFailedScore;  // what NLopt sees for a failed walk
  std::exception_ptr error;       // thrown inside the callback, rethrown after NLopt returns

  double evaluate(const std::vector<double>* values) {
    TuningEvaluation e;
    e.values = values ? *values : std::vector<double>(parameters.size(), kNaN);
    try {
      const Scenario s =
          load_scenario(scenario, values ? tuning_overrides(fixed, parameters, *values) : fixed);
      const WalkResult walk = simulate_walk(s);
      e.score = walk_score(walk, metric);
      if (!std::isfinite(e.score)) {
        e.score = kFailedScore;
        e.failure = "the metric is not finite (no sample it measures)";
      } else if (!walk.metrics.survived()) {
        e.failure = walk.metrics.fell ? "fell" : walk.metrics.falling_at_end ? "falling at the end" : "infeasible samples";
      }
    } catch (const std::exception& ex) {  // a value the scenario refuses, a height out of reach, …
      e.score = kFailedScore;
      e.failure = ex.what();
    }
    if (!e.failure.empty()) e.score = kFailedScore;
    result.evaluations.push_back(e);
    const int index = static_cast<int>(result.evaluations.size()) - 1;
    const TuningEvaluation& best = result.evaluations[static_cast<std::size_t>(result.best)];
    if (e.failure.empty() && (!best.failure.empty() || e.score < best.score)) result.best = index;
    if (progress) progress(index, e);
    return e.failure.empty() ? e.score : penalty;
  }
};

// Nothing may unwind through NLopt's C frames: an exception is kept and NLopt stopped.
double objective(unsigned n, const double* x, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  Search& search = *static_cast<Search*>(data);
  try {
    std::vector<double> values(n);
    for (unsigned i = 0; i < n; ++i) values[i] = value_of(search.parameters[i], x[i]);
    return search.evaluate(&values);
  } catch (...) {
    search.error = std::current_exception();
    nlopt_force_stop(search.opt);
    return search.penalty;
  }
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};

}  // namespace

std::string_view to_string(TuningMetric metric) {
  switch (metric) {
    case TuningMetric::VelocityError: return "velocity_error";
    case TuningMetric::LateralVelocityError: return "lateral_velocity_error";
    case TuningMetric::CopMargin: return "cop_margin";
    case TuningMetric::SolveTime: return "solve_time";
  }
  return "unknown";
}

TuningMetric parse_tuning_metric(std::string_view name) {
  for (TuningMetric m : {TuningMetric::VelocityError, TuningMetric::LateralVelocityError, TuningMetric::CopMargin,
                         TuningMetric::SolveTime})
    if (to_string(m) == name) return m;
  throw std::invalid_argument("--metric '" + std::string(name) +
                              "': expected velocity_error, lateral_velocity_error, cop_margin or solve_time");
}

double walk_score(const WalkResult& walk, TuningMetric metric) {
  const WalkMetrics& m = walk.metrics;
  if (!m.survived()) return kFailedScore;
  double sum = 0.0;
  int count = 0;
  switch (metric) {
    case TuningMetric::VelocityError:
      for (const SegmentMetrics& s : m.segments)
        if (s.samples > 0 && s.reference.squaredNorm() > 0.0) sum += s.error, ++count;
      return count > 0 ? sum / count : 0.0;
    case TuningMetric::LateralVelocityError:  // world frame: meant for walks that do not turn
      for (const SegmentMetrics& s : m.segments)
        if (s.samples > 0 && s.reference.y() != 0.0) sum += std::abs(s.mean_velocity.y() - s.reference.y()), ++count;
      return count > 0 ? sum / count : 0.0;
    case TuningMetric::CopMargin: return -m.min_cop_margin;
    case TuningMetric::SolveTime: return m.solve_us_median;
  }
  return kFailedScore;
}

std::vector<ScenarioOverride> tuning_overrides(const std::vector<ScenarioOverride>& fixed,
                                               const std::vector<TuningParameter>& parameters,
                                               const std::vector<double>& values) {
  std::vector<ScenarioOverride> all = fixed;
  for (std::size_t i = 0; i < parameters.size(); ++i) all.push_back({parameters[i].key, number(values[i])});
  return all;
}

TuningResult tune(const std::filesystem::path& scenario, const std::vector<ScenarioOverride>& fixed,
                  const std::vector<TuningParameter>& parameters, TuningMetric metric, const TuningOptions& options,
                  const std::function<void(int, const TuningEvaluation&)>& progress) {
  if (parameters.empty()) throw std::invalid_argument("stride tune: give at least one --param NAME=LO:HI");
  for (const TuningParameter& p : parameters) {
    const std::string what = "--param " + p.key + "=" + number(p.low) + ":" + number(p.high);
    if (!(std::isfinite(p.low) && std::isfinite(p.high) && p.low < p.high))
      throw std::invalid_argument(what + ": needs finite LO < HI");
    if (p.log && !(p.low > 0.0)) throw std::invalid_argument(what + ":log: a log range needs LO > 0");
  }
  nlopt_algorithm algorithm;
  if (options.algorithm == "bobyqa")
    algorithm = NLOPT_LN_BOBYQA;
  else if (options.algorithm == "cobyla")
    algorithm = NLOPT_LN_COBYLA;
  else if (options.algorithm == "sbplx")
    algorithm = NLOPT_LN_SBPLX;
  else
    throw std::invalid_argument("--algorithm '" + options.algorithm + "': expected bobyqa, cobyla or sbplx");
  if (options.budget < 2) throw std::invalid_argument("--budget " + std::to_string(options.budget) + ": needs at least 2 walks");
  const unsigned n = static_cast<unsigned>(parameters.size());
  if (options.algorithm == "bobyqa" && n < 2)
    throw std::invalid_argument("--algorithm bobyqa needs at least two parameters (NLopt's BOBYQA); use sbplx or cobyla");

  (void)load_scenario(scenario, fixed);  // the scenario as given must read (ScenarioError)
  // A key the scenario does not have is a usage error, not a failed walk.
  for (const TuningParameter& p : parameters) {
    try {
      (void)load_scenario(scenario, tuning_overrides(fixed, {p}, {p.low}));
    } catch (const ScenarioError& e) {
      if (std::string(e.what()).find("unknown key") != std::string::npos)
        throw std::invalid_argument("--param " + p.key + ": " + e.what());
    }
  }
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(nlopt_create(algorithm, n));
  Search search{scenario, fixed, parameters, metric, progress, opt.get(), {}, kFailedScore, nullptr};
  search.evaluate(nullptr);  // the baseline
  // A failed walk scores far above any walk that did not fail (solve_time is in µs).
  if (search.result.evaluations[0].failure.empty())
    search.penalty = kFailedScore * std::max(1.0, 10.0 * std::abs(search.result.evaluations[0].score));
  const std::vector<double> zero(n, 0.0), one(n, 1.0), step(n, 0.25);
  nlopt_set_lower_bounds(opt.get(), zero.data());
  nlopt_set_upper_bounds(opt.get(), one.data());
  nlopt_set_initial_step(opt.get(), step.data());
  nlopt_set_min_objective(opt.get(), objective, &search);
  nlopt_set_maxeval(opt.get(), options.budget - 1);
  nlopt_set_xtol_abs1(opt.get(), 1e-4);
  std::vector<double> x(n, 0.5);
  double best = 0.0;
  const nlopt_result code = nlopt_optimize(opt.get(), x.data(), &best);
  if (search.error) std::rethrow_exception(search.error);
  search.result.stop = nlopt_result_to_string(code);
  if (code < 0 && code != NLOPT_ROUNDOFF_LIMITED)
    throw std::runtime_error("stride tune: NLopt's " + options.algorithm + " failed (" + search.result.stop + ")");
  return search.result;
}

}  // namespace stride::walking
