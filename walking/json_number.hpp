#pragma once
// JSON has no NaN or infinity: a metric that does not exist (a segment shorter than two steps, a
// truth without reachable samples) is written as null.
#include <cmath>

#include <nlohmann/json.hpp>

namespace stride::walking {

inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace stride::walking
