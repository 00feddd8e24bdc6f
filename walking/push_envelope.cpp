#include <stride/walking/push_envelope.hpp>

#include <string>

#include <stride/walking/closed_loop.hpp>

namespace stride::walking {

PushEnvelope find_push_envelope(const Scenario& scenario, std::size_t push_index, double tolerance,
                                double max_size) {
  if (push_index >= scenario.pushes.size())
    throw ScenarioError("pushes[" + std::to_string(push_index) +
                        "]: the push envelope needs this push (the scenario has " +
                        std::to_string(scenario.pushes.size()) + ")");
  const Push& push = scenario.pushes[push_index];
  const Eigen::Vector2d given(push.dvx, push.dvy);
  if (given.norm() == 0.0)
    throw ScenarioError("pushes[" + std::to_string(push_index) +
                        "]: a zero push has no direction to scale");
  PushEnvelope e;
  e.direction = given.normalized();
  const auto survives = [&](double size) {
    Scenario s = scenario;
    s.pushes[push_index].dvx = size * e.direction.x();
    s.pushes[push_index].dvy = size * e.direction.y();
    ++e.runs;
    return simulate_walk(s).metrics.survived();
  };
  double lo = 0.0, hi = max_size;
  if (survives(hi)) {
    e.survived = e.failed = hi;  // survives everything up to max_size
    return e;
  }
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (survives(mid) ? lo : hi) = mid;
  }
  e.survived = lo;
  e.failed = hi;
  return e;
}

}  // namespace stride::walking
