#pragma once
// The largest push a scenario's controller survives (issue 5): the push's direction kept, its
// size found by bisection on WalkMetrics::survived() (no fall, no infeasible sample).
#include <cstddef>

#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct PushEnvelope {
  double survived = 0.0;  // the largest size [m/s] found to survive
  double failed = 0.0;    // the smallest size found to fail (survived + tolerance, or less)
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();  // unit, of the scenario's push
  int runs = 0;
};

/// Bisection over the size of push `push_index` in (0, max_size], to `tolerance` [m/s].
/// Throws ScenarioError if the scenario has no such push or its size is zero.
PushEnvelope find_push_envelope(const Scenario& scenario, std::size_t push_index = 0,
                                double tolerance = 0.005, double max_size = 2.0);

}  // namespace stride::walking
