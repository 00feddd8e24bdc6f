// The linear walking MPC of chapter 2 in closed loop (issue 5).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "walking/closed_loop.hpp"
#include "walking/gait_schedule.hpp"

namespace stride::walking {
namespace {

// The §2.3 scenario (scenarios/herdt2010.yaml), built in code.
Scenario herdt2010() {
  Scenario s;
  s.name = "herdt2010";
  s.duration = 20.0;
  s.gait.first_step_right = true;
  s.references = {{0.0, 0.0, 0.0, 0.0},
                  {0.8, 0.3, 0.0, 0.0},
                  {6.0, 0.0, -0.2, 0.0},
                  {12.0, 0.3, 0.0, 0.0},
                  {18.0, 0.0, 0.0, 0.0}};
  s.pushes = {{2.4, 0.0, 0.2}};
  return s;
}

TEST(Walking, Herdt2010ClosedLoop) {
  const Scenario s = herdt2010();
  const WalkResult r = simulate_walk(s);
  const WalkMetrics& m = r.metrics;
  std::cout << "[ info     ] min CoP margin " << m.min_cop_margin << " m, DS "
            << m.min_cop_margin_double_support << ", steps " << m.steps << ", infeasible "
            << m.infeasible_samples << ", solve median " << m.solve_us_median << " us, p95 "
            << m.solve_us_p95 << ", iterations mean " << m.qp_iterations_mean << " max "
            << m.qp_iterations_max << "\n";
  for (const SegmentMetrics& g : m.segments)
    std::cout << "[ info     ] segment " << g.start << "-" << g.end << " ref "
              << g.reference.transpose() << " mean " << g.mean_velocity.transpose() << " error "
              << g.error << "\n";
  EXPECT_EQ(m.infeasible_samples, 0);
  EXPECT_GE(m.min_cop_margin, s.robot.cop_margin - 1e-6);
}

}  // namespace
}  // namespace stride::walking
