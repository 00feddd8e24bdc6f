#pragma once
// Derivative-free tuning of a walking scenario's numbers against a closed-loop metric (issue 18,
// `stride tune`): each evaluation puts the candidate values into the scenario's YAML (the keys
// as `stride sweep` spells them, "weights.jerk"), walks it (simulate_walk) and scores the walk.
// NLopt's BOBYQA, COBYLA or Sbplx searches the box of the parameters' ranges, each mapped to
// [0, 1] (linearly, or in log10 for ranges marked log, such as weights spanning decades). These
// algorithms evaluate one point after the other, so the walks run one at a time.
//
// A walk that falls, ends falling, has infeasible samples, whose metric is not finite, or whose
// scenario the loader refuses (a value out of its range) fails: it is recorded with kFailedScore
// and why, never taken as the best, and NLopt sees a penalty far above any score of a walk that
// did not fail (1000 · max(1, 10 |baseline score|)), so the search moves away from it. The
// scenario as given is evaluated first (evaluation 0, the baseline); the search starts at the
// middle of the box. A --param key the scenario does not have is an error before any walk.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct TuningParameter {
  std::string key;  // a scenario key, "weights.mean_velocity"
  double low = 0.0, high = 1.0;
  bool log = false;  // search log10 between low and high (both > 0)
};

enum class TuningMetric {
  VelocityError,         // mean over the segments with a non-zero reference of their error [m/s]
  LateralVelocityError,  // mean over the segments with a sideways reference of |mean ẏ − ẏ_ref| [m/s]
  CopMargin,             // −(the smallest CoP margin) [m]: larger margins score lower
  SolveTime,             // the median controller step [µs]
};
/// "velocity_error", "lateral_velocity_error", "cop_margin", "solve_time".
std::string_view to_string(TuningMetric metric);
/// The metric of that name; throws std::invalid_argument listing the names.
TuningMetric parse_tuning_metric(std::string_view name);

inline constexpr double kFailedScore = 1e3;

/// The walk's score (lower is better), kFailedScore if it did not survive (may be non-finite,
/// e.g. cop_margin of a walk without a single support).
double walk_score(const WalkResult& walk, TuningMetric metric);

struct TuningOptions {
  std::string algorithm = "bobyqa";  // bobyqa, cobyla, sbplx
  int budget = 30;                   // walks, the baseline's included (≥ 2)
};

struct TuningEvaluation {
  std::vector<double> values;  // per parameter (the baseline: NaN, the scenario's own)
  double score = kFailedScore;
  std::string failure;  // why it scored kFailedScore, or empty
};

struct TuningResult {
  std::vector<TuningEvaluation> evaluations;  // [0]: the baseline
  int best = 0;  // index of the lowest score among the walks that did not fail (0 if none did)
  std::string stop;                            // NLopt's reason, e.g. "MAXEVAL_REACHED"
};

/// Tunes `parameters` of the scenario file (with `fixed` overrides put in first) for `metric`.
/// Throws std::invalid_argument for bad parameters or options (naming them), ScenarioError if
/// the scenario as given cannot be read, std::runtime_error if NLopt fails, and what `progress`
/// throws. `progress` sees each evaluation as it ends.
TuningResult tune(const std::filesystem::path& scenario, const std::vector<ScenarioOverride>& fixed,
                  const std::vector<TuningParameter>& parameters, TuningMetric metric, const TuningOptions& options,
                  const std::function<void(int, const TuningEvaluation&)>& progress = {});

/// The overrides that put an evaluation's values into the scenario.
std::vector<ScenarioOverride> tuning_overrides(const std::vector<ScenarioOverride>& fixed,
                                               const std::vector<TuningParameter>& parameters,
                                               const std::vector<double>& values);

}  // namespace stride::walking
