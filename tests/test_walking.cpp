// The thesis' claims about the velocity-reference walking MPC of chapter 2 (issue 5), measured
// in closed loop on the exact LIPM.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/push_envelope.hpp>
#include <stride/walking/walking_mpc.hpp>

namespace stride::walking {
namespace {

Scenario shipped(const std::string& name) {
  return load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// Whether `foot` lies in the foot-placement polygon (2.62) of a foot placed relative to
// `support` (mirrored for a left foot), to `tolerance`.
bool in_polygon(const Robot& robot, const FootPose& support, const FootPose& foot, bool right_foot,
                double tolerance) {
  const Eigen::Vector2d d = foot.position - support.position;
  const double c = std::cos(support.yaw), s = std::sin(support.yaw);
  Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  if (!right_foot) local.y() = -local.y();
  const auto& v = robot.foot_polygon;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const Eigen::Vector2d a = v[j], b = v[(j + 1) % v.size()];
    const double cross = (b - a).x() * (local - a).y() - (b - a).y() * (local - a).x();
    if (cross < -tolerance * (b - a).norm()) return false;  // right of a counter-clockwise edge
  }
  return true;
}

TEST(Walking, Herdt2010KeepsTheCopInsideAndAbsorbsThePush) {
  const Scenario s = shipped("herdt2010");
  const WalkResult r = simulate_walk(s);
  const WalkMetrics& m = r.metrics;
  std::cout << "[ info     ] min CoP margin " << m.min_cop_margin << " m (standing "
            << m.min_cop_margin_double_support << "), " << m.steps << " steps, infeasible "
            << m.infeasible_samples << "\n";
  for (const SegmentMetrics& g : m.segments)
    std::cout << "[ info     ] reference from " << g.start << " s (" << g.reference.transpose()
              << "): two-step mean velocity (" << g.mean_velocity.transpose() << ")\n";
  // The CoP never leaves the soles shrunk by the margin (2.57): single and double support.
  EXPECT_GE(m.min_cop_margin, s.robot.cop_margin - 1e-9);
  EXPECT_GE(m.min_cop_margin_double_support, s.robot.cop_margin - 1e-9);
  EXPECT_EQ(m.infeasible_samples, 0);
  // Every landing in the polygon (2.62) relative to the support foot it steps from: the first
  // one relative to the initial stance's other foot (footprints: left, right, landings…).
  for (std::size_t i = 2; i < r.footprints.size(); ++i) {
    const bool right = (i % 2 == 0) == s.gait.first_step_right;
    const std::size_t support = i > 2 ? i - 1 : (s.gait.first_step_right ? 0 : 1);
    EXPECT_TRUE(in_polygon(s.robot, r.footprints[support], r.footprints[i], right, 1e-9))
        << "landing " << i - 1;
  }
  // The push at 2.4 s is absorbed: the two-step mean forward speed over the first walking
  // segment (which contains it) and the later one within 5 % of 0.3 m/s; it stops aligned.
  ASSERT_EQ(m.segments.size(), 5u);
  EXPECT_NEAR(m.segments[1].mean_velocity.x(), 0.3, 0.05 * 0.3);
  EXPECT_NEAR(m.segments[3].mean_velocity.x(), 0.3, 0.05 * 0.3);
  EXPECT_LT(std::abs(m.segments[1].mean_velocity.y()), 0.01);
  // Sideways beyond the polygon's 0.125 m/s: as fast as the feet allow in the right direction,
  // never faster than the cap ("safety prevails", §2.3.1).
  EXPECT_LT(m.segments[2].mean_velocity.y(), -0.05);
  EXPECT_GE(m.segments[2].mean_velocity.y(), -0.125 - 1e-9);
  const WalkSample& last = r.samples.back();
  EXPECT_EQ(last.support, Support::Double);
  EXPECT_NEAR(last.left.position.x(), last.right.position.x(), 1e-9);
  EXPECT_NEAR(last.left.position.y() - last.right.position.y(), s.robot.feet_distance, 1e-9);
  EXPECT_LT(std::abs(last.com(1)) + std::abs(last.com(4)), 0.01);
}

// Time from the reference step at 0.8 s until the CoM velocity first reaches 90 % of 0.3 m/s.
double rise_time(CopMode mode) {
  Scenario s;
  s.duration = 6.0;
  s.references = {{0.0, 0.0, 0.0, 0.0}, {0.8, 0.3, 0.0, 0.0}};
  s.controller.cop_mode = mode;
  const WalkResult r = simulate_walk(s);
  EXPECT_EQ(r.metrics.infeasible_samples, 0);
  for (const WalkSample& w : r.samples)
    if (w.com(1) >= 0.9 * 0.3) return w.t - 0.8;
  return INFINITY;
}

TEST(Walking, SpeedRisesAboutTwiceAsFastAsWithCopTracking) {
  // §2.3.3: the CoP constraints instead of a CoP reference at the foot centres (the baseline,
  // β = 1e3 ≫ the velocity weight) leave the CoP free to accelerate the CoM.
  const double free = rise_time(CopMode::Free), baseline = rise_time(CopMode::FootCentres);
  std::cout << "[ info     ] rise to 90 % of 0.3 m/s: " << free << " s free, " << baseline
            << " s tracking the foot centres (" << baseline / free << "x)\n";
  EXPECT_GE(baseline / free, 1.8);
  EXPECT_LE(baseline / free, 3.0);
}

TEST(Walking, InstantaneousVelocityFallsShortSideways) {
  // §2.3.2: with the instantaneous-velocity term (2.26) alone, one step out of two goes
  // against the lateral reference (no leg crossing), and the mean lateral speed falls well
  // short of a reference the polygon allows (the thesis: about 2/3).
  Scenario s;
  s.duration = 12.0;
  s.references = {{0.0, 0.0, 0.0, 0.0}, {0.8, 0.0, -0.1, 0.0}};
  const WalkResult r = simulate_walk(s);
  const double mean = r.metrics.segments[1].mean_velocity.y();
  std::cout << "[ info     ] lateral reference -0.1 m/s: two-step mean " << mean << " m/s ("
            << mean / -0.1 << " of the reference)\n";
  EXPECT_EQ(r.metrics.infeasible_samples, 0);
  EXPECT_LT(mean, -0.005);          // the right direction
  EXPECT_GT(mean, -0.1 * 2.0 / 3);  // well short
}

TEST(Walking, TwoStepMeanVelocityReachesLateralReferences) {
  // §2.3.2 with the mean-velocity term (2.29): scenarios/lateral_mean_velocity.yaml (horizon
  // 3.2 s = four steps, γ = 1, a weak instantaneous term 0.05, α = β = 1e-6): within 10 % of a
  // 0.1 m/s lateral reference the polygon allows, and the polygon's 0.125 m/s cap for the
  // 0.2 m/s of herdt2010.
  const Scenario allowed = shipped("lateral_mean_velocity");
  Scenario beyond = allowed;
  beyond.references[1].vy = 0.2;
  const WalkResult a = simulate_walk(allowed), b = simulate_walk(beyond);
  const double mean_a = a.metrics.segments[1].mean_velocity.y(),
               mean_b = b.metrics.segments[1].mean_velocity.y();
  std::cout << "[ info     ] two-step mean lateral velocity: " << mean_a << " m/s for 0.1, "
            << mean_b << " m/s for 0.2 (cap 0.125)\n";
  EXPECT_TRUE(a.metrics.survived());
  EXPECT_TRUE(b.metrics.survived());
  EXPECT_NEAR(mean_a, 0.1, 0.01);
  EXPECT_NEAR(mean_b, 0.125, 0.0125);
  EXPECT_LE(mean_b, 0.125 + 1e-9);
  EXPECT_GE(a.metrics.min_cop_margin, allowed.robot.cop_margin - 1e-9);
}

TEST(Walking, PushEnvelopeOfHerdt2010) {
  // The largest lateral push at 2.4 s the controller survives: above it, the no-crossing polygon
  // cannot place the right foot where the CoM goes and the robot falls (no constraint of the QP
  // prevents that, §2.6), which the closed loop detects and reports.
  const Scenario s = shipped("herdt2010");
  const PushEnvelope e = find_push_envelope(s, 0, 0.005);
  std::cout << "[ info     ] push envelope at 2.4 s: " << e.survived << " m/s survived, "
            << e.failed << " m/s fell (" << e.runs << " runs)\n";
  EXPECT_GE(e.survived, 0.2);  // the scenario's own push
  EXPECT_LT(e.survived, 0.5);
  EXPECT_LE(e.failed - e.survived, 0.005 + 1e-12);
  Scenario above = s;
  above.pushes[0].dvy = e.failed;
  const WalkResult fallen = simulate_walk(above);
  EXPECT_TRUE(fallen.metrics.fell);
  EXPECT_GT(fallen.metrics.fall_time, 2.4);
  EXPECT_LT(fallen.samples.size(), 200u);  // stopped at the fall
}

TEST(Walking, TurningFollowsTheYawRateWithinTheOrientationLimits) {
  // scenarios/turning.yaml (like figure 2.7): 0.2 m/s forward turning at 0.3 rad/s from 0.8 s to
  // 12 s. The yaws planned before each QP (§2.4, §2.8.5) rotate the CoP constraints (2.57), the
  // foot-placement polygon (2.62) and the reference; the QP stays linear.
  const Scenario s = shipped("turning");
  const WalkResult r = simulate_walk(s);
  const WalkMetrics& m = r.metrics;
  EXPECT_TRUE(m.survived());
  EXPECT_GE(m.min_cop_margin, s.robot.cop_margin - 1e-9);
  EXPECT_GE(m.min_cop_margin_double_support, s.robot.cop_margin - 1e-9);
  double turned = 0.0;
  for (const WalkSample& w : r.samples) {
    ASSERT_LE(std::abs(w.left.yaw - w.right.yaw), s.robot.max_feet_yaw + 1e-9) << "t = " << w.t;
    const FootState& support = w.support == Support::Right ? w.right : w.left;
    if (w.support != Support::Double) {
      ASSERT_LE(std::abs(w.trunk_yaw - support.yaw), s.robot.max_trunk_foot_yaw + 1e-9)
          << "t = " << w.t;
    }
    turned = w.trunk_yaw;
  }
  // 0.3 rad/s over the 11.2 s of the reference, less the acceleration and the stop.
  std::cout << "[ info     ] turned " << turned
            << " rad; walking segment two-step mean velocity error " << m.segments[1].error
            << " m/s\n";
  EXPECT_NEAR(turned, 0.3 * 11.2, 0.4);
  // Every landing in the polygon of its support foot, in that foot's frame.
  for (std::size_t i = 2; i < r.footprints.size(); ++i) {
    const bool right = (i % 2 == 0) == s.gait.first_step_right;
    const std::size_t support = i > 2 ? i - 1 : (s.gait.first_step_right ? 0 : 1);
    EXPECT_TRUE(in_polygon(s.robot, r.footprints[support], r.footprints[i], right, 1e-9))
        << "landing " << i - 1;
  }
  EXPECT_LT(m.segments[1].error, 0.03);  // the turned reference, tracked as two-step means
}

TEST(Walking, AnInfeasibleSampleIsSoftenedOrFallsBackOnThePreviousPlan) {
  // The foot in the air 1 m outside the polygon one sample before touchdown: (2.25) and (2.62)
  // cannot both hold. The softened QP (ℓ1 penalty) still gives a control, flagged infeasible;
  // without softening the previous plan, shifted, is applied. Never an exception.
  constexpr int P = 8;
  const auto gait_at = [](int j) {
    GaitSchedule gait(P, Support::Left, 1);
    for (int i = 0; i <= j; ++i) gait.advance(false);
    return gait;
  };
  MpcMeasurement in;
  in.left.position = {0.0, 0.1};
  in.right.position = {0.0, -0.1};
  in.velocity_reference = {0.3, 0.0};
  for (const double penalty : {1e4, 0.0}) {
    Scenario s;
    s.controller.soft_constraint_penalty = penalty;
    WalkingMpc mpc(s);
    in.foot_in_air = {0.0, -0.1};
    const MpcSolution& feasible = mpc.step(gait_at(0), in);  // a plan to fall back on
    ASSERT_FALSE(feasible.infeasible);
    in.foot_in_air = {1.0, -1.0};
    const MpcSolution& sol = mpc.step(gait_at(P - 2), in);
    EXPECT_TRUE(sol.infeasible) << "penalty " << penalty;
    EXPECT_EQ(sol.used_previous_plan, penalty == 0.0);
    EXPECT_TRUE(sol.jerk.allFinite());
  }
}

TEST(Walking, AFallIsReportedNotSimulatedToInfinity) {
  Scenario s = shipped("herdt2010");
  s.pushes[0].dvy = 3.0;
  const WalkResult r = simulate_walk(s);
  EXPECT_TRUE(r.metrics.fell);
  EXPECT_FALSE(r.metrics.survived());
  for (const WalkSample& w : r.samples) ASSERT_TRUE(w.com.allFinite());
}

TEST(Walking, ARunEndingMidFallSaysSo) {
  // A standing robot pushed forward by 0.6 m/s in its last sample: its capture point is then
  // 0.6 / ω = 17 cm ahead, beyond the soles, but the CoM has not left them yet.
  Scenario s = shipped("herdt2010");
  s.duration = 3.0;
  s.references.resize(1);
  s.pushes = {Push{}};
  s.pushes[0].time = 2.95;
  s.pushes[0].dvx = 0.6;
  const WalkResult falling = simulate_walk(s);
  EXPECT_FALSE(falling.metrics.fell);
  EXPECT_TRUE(falling.metrics.falling_at_end);
  EXPECT_LT(falling.metrics.final_capture_margin, -0.05);
  EXPECT_FALSE(falling.metrics.survived());
  const WalkResult standing = simulate_walk(shipped("herdt2010"));
  EXPECT_FALSE(standing.metrics.falling_at_end);
  EXPECT_GT(standing.metrics.final_capture_margin, 0.0);
}

// Signed distance of p to the edges of the double support spanned by the aligned feet (positive
// inside), in the frame of the feet.
double standing_margin(const Robot& robot, const WalkSample& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d middle = 0.5 * (s.left.position.head<2>() + s.right.position.head<2>());
  const double yaw = 0.5 * (s.left.yaw + s.right.yaw);
  const Eigen::Vector2d local = rotate(-yaw, p - middle);
  return std::min(0.5 * robot.sole_length - std::abs(local.x()),
                  0.5 * (robot.sole_width + robot.feet_distance) - std::abs(local.y()));
}

// Issue 14: a robot told to stop stands indefinitely. Every shipped walk, extended by 60 s of
// standing: it stays up, the CoP keeps its margin, and the CoM comes to rest inside the soles
// where the CoP can hold it (controller.capture_margin further in). Before the terminal
// capture-point bound, herdt2010 fell at 22.4 s and turning (to 40 s) at 15.6 s.
class Standing : public ::testing::TestWithParam<std::string> {};

TEST_P(Standing, SixtySecondsAfterTheStopTheRobotStandsStill) {
  Scenario s = shipped(GetParam());
  ASSERT_TRUE(s.references.back().is_zero()) << "the shipped walk ends with a stop";
  s.duration += 60.0;
  const WalkResult r = simulate_walk(s);
  const WalkMetrics& m = r.metrics;
  std::cout << "[ info     ] " << GetParam() << ": final capture margin "
            << m.final_capture_margin << " m, min CoP margin " << m.min_cop_margin
            << " m (standing " << m.min_cop_margin_double_support << ")\n";
  ASSERT_FALSE(m.fell) << "fell at " << m.fall_time << " s";
  EXPECT_FALSE(m.falling_at_end);
  EXPECT_EQ(m.infeasible_samples, 0);
  EXPECT_GE(m.min_cop_margin, s.robot.cop_margin - 1e-9);
  EXPECT_GE(m.min_cop_margin_double_support, s.robot.cop_margin - 1e-9);
  // Over the last 50 s: standing, at rest, the CoM and the CoP where the CoP can hold it, with
  // room to correct.
  const double hold = s.robot.cop_margin + s.controller.capture_margin;
  int checked = 0;
  for (const WalkSample& w : r.samples) {
    if (w.t < s.duration - 50.0) continue;
    ++checked;
    ASSERT_EQ(w.support, Support::Double) << "t = " << w.t;
    const Eigen::Vector2d com(w.com(0), w.com(3)), velocity(w.com(1), w.com(4));
    ASSERT_LT(velocity.norm(), 1e-4) << "t = " << w.t;
    // The CoM creeps onto the capture point of the plans' last stage (sub-millimetre).
    ASSERT_GE(standing_margin(s.robot, w, com), hold - 1e-3) << "t = " << w.t;
    ASSERT_GE(standing_margin(s.robot, w, w.cop), hold - 1e-3) << "t = " << w.t;
  }
  EXPECT_EQ(checked, 500);
  EXPECT_GE(m.final_capture_margin, hold - 1e-6);
}

INSTANTIATE_TEST_SUITE_P(ShippedWalks, Standing,
                         ::testing::Values("herdt2010", "lateral_mean_velocity", "turning"));

TEST(Walking, APushAtTimeZeroActsOnTheInitialState) {
  // Validation accepts t = 0 (the scenario is [0, duration]); before, such a push was skipped.
  Scenario s = shipped("herdt2010");
  s.duration = 1.0;
  s.references.resize(1);
  s.pushes = {Push{}};
  s.pushes[0].time = 0.0;
  s.pushes[0].dvx = 0.05;
  s.pushes[0].dvy = -0.1;
  const WalkResult r = simulate_walk(s);
  ASSERT_FALSE(r.samples.empty());
  EXPECT_EQ(r.samples[0].com(1), 0.05);  // ċ_x, ċ_y at the first sample: the push itself
  EXPECT_EQ(r.samples[0].com(4), -0.1);
}


// controller.prepare_phases builds every gait phase's QP solver before the walk: none is built
// by a sample then (none is prepared without it), and the walk is the one without preparation
// up to rounding (a phase's first condense computes its rows' bounds by another path than the
// later ones). Straight ahead, and turning (the rows then change with the yaws, the phases not).
TEST(Walking, PreparedPhasesChangeNoSampleAndLeaveNoSolverToBuildInTheLoop) {
  for (const char* name : {"herdt2010", "turning"}) {
    SCOPED_TRACE(name);
    Scenario s = shipped(name);
    s.controller.prepare_phases = true;
    const WalkResult prepared = simulate_walk(s);
    s.controller.prepare_phases = false;
    const WalkResult plain = simulate_walk(s);
    EXPECT_GT(prepared.solvers_prepared, 2);
    EXPECT_EQ(prepared.solvers_built_in_loop, 0);
    EXPECT_EQ(plain.solvers_prepared, 0);
    EXPECT_EQ(plain.solvers_built_in_loop, prepared.solvers_prepared);
    ASSERT_EQ(prepared.samples.size(), plain.samples.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < plain.samples.size(); ++i) {
      const WalkSample &a = prepared.samples[i], &b = plain.samples[i];
      worst = std::max(worst, (a.com - b.com).lpNorm<Eigen::Infinity>());
      EXPECT_EQ(a.qp_iterations, b.qp_iterations) << i;
      EXPECT_EQ(a.qp_variables, b.qp_variables) << i;
    }
    EXPECT_LT(worst, 1e-9);
  }
}

}  // namespace
}  // namespace stride::walking
