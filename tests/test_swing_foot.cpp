// walking::SwingFootTrajectory (§3.6.4, (3.39)–(3.48)): boundary conditions, coefficients
// against an independent derivation, derivatives against finite differences, C² replanning,
// linearity in the landing position, clamping outside the flight and input checks.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include <stride/walking/swing_foot.hpp>
#include "test_support.hpp"

namespace stride::walking {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A foot in the middle of some motion: every derivative non-zero.
FootState moving_foot() {
  FootState s;
  s.position << 0.1, -0.05, 0.0;
  s.velocity << 0.3, 0.2, 0.0;
  s.acceleration << -1.5, 2.0, 0.0;
  s.yaw = 0.2;
  s.yaw_rate = -0.4;
  return s;
}

constexpr double kT0 = 0.3, kTouchdown = 1.0;
const Eigen::Vector2d kLanding(0.35, 0.12);
constexpr double kLandingYaw = 0.5;

SwingFootTrajectory moving_swing(double step_height = 0.05) {
  SwingFootTrajectory swing;
  swing.start(moving_foot(), kT0, kLanding, kLandingYaw, kTouchdown, step_height);
  return swing;
}

// A bad input throws std::invalid_argument (test_support.hpp: message_of, contains).
std::string message_of(const std::function<void()>& f) {
  return testing::invalid_argument_message(f);
}
using testing::contains;

TEST(SwingFootBoundary, InitialAndFinalStates) {
  const SwingFootTrajectory swing = moving_swing();
  const FootState now = moving_foot();
  const FootState first = swing.at(kT0);
  EXPECT_NEAR((first.position - now.position).norm(), 0.0, 1e-15);
  EXPECT_NEAR((first.velocity - now.velocity).norm(), 0.0, 1e-15);
  EXPECT_NEAR((first.acceleration - now.acceleration).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(first.yaw, now.yaw);
  EXPECT_DOUBLE_EQ(first.yaw_rate, now.yaw_rate);
  // The left limit at touchdown: the polynomials' end values (up to ε times the derivative).
  const double eps = 1e-9;
  const FootState last = swing.at(kTouchdown - eps);
  EXPECT_NEAR((last.position.head<2>() - kLanding).norm(), 0.0, 1e-8);
  EXPECT_NEAR(last.position.z(), 0.0, 1e-8);
  EXPECT_NEAR(last.velocity.norm(), 0.0, 1e-6);
  EXPECT_NEAR(last.acceleration.norm(), 0.0, 1e-5);
  EXPECT_NEAR(last.yaw, kLandingYaw, 1e-8);
  EXPECT_NEAR(last.yaw_rate, 0.0, 1e-6);
}

TEST(SwingFootBoundary, HeightLiftsToTheApexWithZeroVerticalVelocity) {
  SwingFootTrajectory swing;
  swing.start(FootState{}, 0.0, kLanding, 0.0, 0.8, 0.07);
  const double apex = 0.4;
  EXPECT_DOUBLE_EQ(swing.at(0.0).position.z(), 0.0);
  EXPECT_DOUBLE_EQ(swing.at(0.0).velocity.z(), 0.0);
  EXPECT_NEAR(swing.at(apex).position.z(), 0.07, 1e-15);
  EXPECT_NEAR(swing.at(apex).velocity.z(), 0.0, 1e-14);
  EXPECT_NEAR(swing.at(apex - 1e-9).velocity.z(), 0.0, 1e-8);
  EXPECT_NEAR(swing.at(0.8 - 1e-9).velocity.z(), 0.0, 1e-8);
  EXPECT_NEAR(swing.at(0.8 - 1e-9).position.z(), 0.0, 1e-12);
  for (double t = 0.0; t <= 0.8; t += 0.01) {  // never below the ground nor above the apex
    EXPECT_GE(swing.at(t).position.z(), -1e-15) << t;
    EXPECT_LE(swing.at(t).position.z(), 0.07 + 1e-15) << t;
  }
  EXPECT_DOUBLE_EQ(SwingFootTrajectory::kDefaultStepHeight, 0.05);
}

// (3.43)–(3.48) derived independently: the 6×6 system of q, q̇, q̈ at τ = 0 and τ = D for the
// unknowns (a, b, c, d, e, f) of (3.39)–(3.41).
TEST(SwingFootBoundary, CoefficientsSolveTheBoundaryValueProblem) {
  const SwingFootTrajectory swing = moving_swing();
  const FootState now = moving_foot();
  const double D = kTouchdown - kT0;
  auto rows = [](double tau) {
    Eigen::Matrix<double, 3, 6> m;
    for (int k = 0; k < 6; ++k) {
      const int power = 5 - k;  // coefficient k multiplies τ^power
      m(0, k) = std::pow(tau, power);
      m(1, k) = power >= 1 ? power * std::pow(tau, power - 1) : 0.0;
      m(2, k) = power >= 2 ? power * (power - 1) * std::pow(tau, power - 2) : 0.0;
    }
    return m;
  };
  Eigen::Matrix<double, 6, 6> conditions;
  conditions << rows(0.0), rows(D);
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<double, 6, 1> values;
    values << now.position(axis), now.velocity(axis), now.acceleration(axis), kLanding(axis), 0.0,
        0.0;
    const Eigen::Matrix<double, 6, 1> expected = conditions.fullPivLu().solve(values);
    EXPECT_TRUE(swing.horizontal_coefficients(axis).isApprox(expected, 1e-10))
        << "axis " << axis << ": " << swing.horizontal_coefficients(axis).transpose() << " vs "
        << expected.transpose();
  }
  EXPECT_THROW(swing.horizontal_coefficients(2), std::out_of_range);
}

TEST(SwingFootDerivatives, MatchCentralFiniteDifferences) {
  const SwingFootTrajectory swing = moving_swing();
  const double h = 1e-5;
  for (double t : {0.31, 0.45, 0.6, 0.64, 0.66, 0.8, 0.99}) {  // both height pieces
    const FootState s = swing.at(t), before = swing.at(t - h), after = swing.at(t + h);
    const Eigen::Vector3d velocity = (after.position - before.position) / (2 * h);
    const Eigen::Vector3d acceleration = (after.velocity - before.velocity) / (2 * h);
    const Eigen::Vector3d second = (after.position - 2 * s.position + before.position) / (h * h);
    EXPECT_NEAR((velocity - s.velocity).norm(), 0.0, 1e-7) << t;
    EXPECT_NEAR((acceleration - s.acceleration).norm(), 0.0, 1e-6) << t;
    EXPECT_NEAR((second - s.acceleration).norm(), 0.0, 1e-3) << t;
    EXPECT_NEAR((after.yaw - before.yaw) / (2 * h), s.yaw_rate, 1e-8) << t;
    EXPECT_NEAR((after.yaw_rate - before.yaw_rate) / (2 * h), s.yaw_acceleration, 1e-7) << t;
  }
}

// The MPC moves the landing each sample: replanning from the state at t_r keeps position,
// velocity and acceleration continuous (horizontally and vertically); yaw and its rate too.
TEST(SwingFootReplanning, IsC2ContinuousAtTheReplanningInstant) {
  for (double t_replan : {0.5, 0.7, 0.9}) {  // before and after the apex at 0.65
    const SwingFootTrajectory original = moving_swing();
    SwingFootTrajectory replanned = original;
    const Eigen::Vector2d new_landing(0.42, 0.02);
    replanned.replan(t_replan, new_landing, 0.3, kTouchdown);
    const FootState left = original.at(t_replan);
    const double eps = 1e-7;
    const FootState right = replanned.at(t_replan + eps);
    EXPECT_NEAR((right.position - left.position).norm(), 0.0, 1e-6) << t_replan;
    EXPECT_NEAR((right.velocity - left.velocity).norm(), 0.0, 1e-4) << t_replan;
    EXPECT_NEAR((right.acceleration - left.acceleration).norm(), 0.0, 1e-3) << t_replan;
    EXPECT_NEAR(right.yaw, left.yaw, 1e-6);
    EXPECT_NEAR(right.yaw_rate, left.yaw_rate, 1e-4);
    // At the instant itself both are the same state.
    const FootState same = replanned.at(t_replan);
    EXPECT_NEAR((same.position - left.position).norm(), 0.0, 1e-14);
    EXPECT_NEAR((same.velocity - left.velocity).norm(), 0.0, 1e-13);
    EXPECT_NEAR((same.acceleration - left.acceleration).norm(), 0.0, 1e-12);
    // It now lands where asked, and with an unchanged touchdown the height is unchanged.
    EXPECT_NEAR((replanned.at(kTouchdown - 1e-9).position.head<2>() - new_landing).norm(), 0.0,
                1e-8);
    EXPECT_EQ(replanned.at(kTouchdown).position.head<2>(), new_landing);
    for (double t = t_replan; t < kTouchdown; t += 0.01)
      EXPECT_NEAR(replanned.at(t).position.z(), original.at(t).position.z(), 1e-12) << t;
    EXPECT_DOUBLE_EQ(replanned.start_time(), t_replan);
    EXPECT_DOUBLE_EQ(replanned.lift_off_time(), kT0);
  }
}

TEST(SwingFootReplanning, StartFromTheMidFlightStateGivesTheSameHorizontalPlan) {
  SwingFootTrajectory replanned = moving_swing(), restarted = moving_swing();
  const FootState mid = restarted.at(0.55);
  replanned.replan(0.55, {0.3, 0.3}, 0.1, 1.1);
  restarted.start(mid, 0.55, {0.3, 0.3}, 0.1, 1.1);
  for (double t = 0.55; t < 1.1; t += 0.05) {
    EXPECT_NEAR((replanned.at(t).position.head<2>() - restarted.at(t).position.head<2>()).norm(),
                0.0, 1e-14);
    EXPECT_NEAR(replanned.at(t).yaw, restarted.at(t).yaw, 1e-14);
  }
}

TEST(SwingFootReplanning, LaterTouchdownAfterTheApexOnlyDescends) {
  SwingFootTrajectory swing;
  swing.start(FootState{}, 0.0, kLanding, 0.0, 0.8);
  swing.replan(0.6, kLanding, 0.0, 1.2);  // past the apex at 0.4: no second rise
  for (double t = 0.6; t < 1.2; t += 0.01) EXPECT_LE(swing.at(t).position.z(), 0.05) << t;
  EXPECT_THROW(swing.replan(1.3, kLanding, 0.0, 1.4), std::invalid_argument);  // landed
  EXPECT_THROW(swing.replan(0.5, kLanding, 0.0, 1.4), std::invalid_argument);  // before t0
}

// (3.43)–(3.45) are linear in p_n: the trajectory is affine in the landing position.
TEST(SwingFootLinearity, TrajectoryIsAffineInTheLanding) {
  auto position = [](const Eigen::Vector2d& landing, double t) {
    SwingFootTrajectory swing;
    swing.start(moving_foot(), kT0, landing, kLandingYaw, kTouchdown);
    return swing.at(t);
  };
  const Eigen::Vector2d l1(0.3, -0.1), l2(-0.05, 0.25), zero = Eigen::Vector2d::Zero();
  for (double t : {0.35, 0.6, 0.95}) {
    const FootState base = position(zero, t), s1 = position(l1, t), s2 = position(l2, t);
    const FootState combined = position(2.0 * l1 - 0.5 * l2, t);
    const Eigen::Vector3d expected =
        base.position + 2.0 * (s1.position - base.position) - 0.5 * (s2.position - base.position);
    EXPECT_NEAR((combined.position - expected).norm(), 0.0, 1e-14) << t;
    const Eigen::Vector3d expected_velocity =
        base.velocity + 2.0 * (s1.velocity - base.velocity) - 0.5 * (s2.velocity - base.velocity);
    EXPECT_NEAR((combined.velocity - expected_velocity).norm(), 0.0, 1e-13) << t;
    // Each axis only depends on its own landing coordinate.
    const FootState shifted_x = position({1.0, 0.0}, t);
    EXPECT_DOUBLE_EQ(shifted_x.position.y(), base.position.y());
  }
}

TEST(SwingFootClamping, BeforeStartIsTheInitialStateAfterTouchdownLandedAtRest) {
  const SwingFootTrajectory swing = moving_swing();
  const FootState now = moving_foot();
  for (double t : {-10.0, 0.0, kT0 - 1e-12}) {
    const FootState s = swing.at(t);
    EXPECT_EQ(s.position, now.position);
    EXPECT_EQ(s.velocity, now.velocity);
    EXPECT_EQ(s.acceleration, now.acceleration);
    EXPECT_EQ(s.yaw, now.yaw);
    EXPECT_EQ(s.yaw_rate, now.yaw_rate);
  }
  for (double t : {kTouchdown, kTouchdown + 1e-12, 5.0}) {
    const FootState s = swing.at(t);
    EXPECT_EQ(s.position, Eigen::Vector3d(kLanding.x(), kLanding.y(), 0.0));
    EXPECT_TRUE(s.velocity.isZero(0.0));
    EXPECT_TRUE(s.acceleration.isZero(0.0));
    EXPECT_EQ(s.yaw, kLandingYaw);
    EXPECT_EQ(s.yaw_rate, 0.0);
    EXPECT_EQ(s.yaw_acceleration, 0.0);
  }
  const SwingFootTrajectory at_rest;  // default: landed at the origin
  EXPECT_TRUE(at_rest.at(1.0).position.isZero(0.0));
}

TEST(SwingFootInput, BadInputThrowsWithAClearMessage) {
  SwingFootTrajectory swing;
  const FootState now = moving_foot();
  EXPECT_TRUE(contains(message_of([&] { swing.start(now, 1.0, kLanding, 0.0, 1.0); }),
                       "SwingFootTrajectory::start: touchdown time 1 must be after the start "
                       "time 1"));
  EXPECT_TRUE(contains(message_of([&] { swing.start(now, 1.0, kLanding, 0.0, 0.5); }),
                       "touchdown time 0.5 must be after"));
  FootState bad = now;
  bad.velocity.y() = kNaN;
  EXPECT_TRUE(contains(message_of([&] { swing.start(bad, 0.0, kLanding, 0.0, 1.0); }),
                       "velocity[1] is NaN"));
  EXPECT_TRUE(contains(message_of([&] { swing.start(now, kNaN, kLanding, 0.0, 1.0); }),
                       "start time is NaN"));
  EXPECT_TRUE(contains(message_of([&] {
                         swing.start(now, 0.0, {kNaN, 0.0}, 0.0, 1.0);
                       }),
                       "landing position[0] is NaN"));
  EXPECT_TRUE(contains(message_of([&] { swing.start(now, 0.0, kLanding, kNaN, 1.0); }),
                       "landing yaw is NaN"));
  EXPECT_TRUE(contains(message_of([&] { swing.start(now, 0.0, kLanding, 0.0, kNaN); }),
                       "touchdown time is NaN"));
  EXPECT_TRUE(contains(message_of([&] { swing.start(now, 0.0, kLanding, 0.0, 1.0, -0.1); }),
                       "step height -0.1 must be finite and >= 0"));
  swing.start(now, 0.0, kLanding, 0.0, 1.0);
  EXPECT_TRUE(contains(message_of([&] { swing.replan(0.5, kLanding, 0.0, 0.5); }),
                       "SwingFootTrajectory::replan: touchdown time 0.5 must be after the "
                       "replanning time 0.5"));
  EXPECT_TRUE(contains(message_of([&] {
                         swing.replan(0.5, {0.0, kNaN}, 0.0, 0.9);
                       }),
                       "landing position[1] is NaN"));
  // A rejected call leaves the plan unchanged.
  EXPECT_EQ(swing.touchdown_time(), 1.0);
  EXPECT_EQ(swing.landing(), kLanding);
}

}  // namespace
}  // namespace stride::walking
