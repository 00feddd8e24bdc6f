// walking::plan_orientations (§2.4, §2.8.5): rest stays rest, a small reference is tracked with
// the feet aligned to the trunk mid-support, large references respect (2.31)–(2.33) and the
// feet's relative yaw, the swing hip rate and the reach of one aligning step (points 7–9,
// checked here from the outputs alone), re-planning one sample later is
// continuous, and bad input throws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <stride/walking/orientation.hpp>
#include "test_support.hpp"

namespace stride::walking {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSlack = 1e-8;

// The thesis' gait: T = 0.1 s, 16 samples, 7 samples of single support and one of double
// support per step. The left foot supports samples 0..3, then the right 4..11, the left 12..19.
OrientationInput walking_input(double reference_yaw_rate) {
  OrientationInput in;
  in.sample_time = 0.1;
  in.samples = 16;
  in.reference_yaw_rate = reference_yaw_rate;
  in.support_foot = Foot::Left;
  in.steps = {{4, 11, Foot::Right}, {12, 19, Foot::Left}};
  return in;
}

// The samples 0..N of the support phase of foot k (0: the current support foot).
std::pair<int, int> support_samples(const OrientationInput& in, std::size_t k) {
  if (k == 0) return {0, in.steps.empty() ? in.samples : in.steps.front().first_sample - 1};
  const SupportPhase& p = in.steps[k - 1];
  return {p.first_sample, std::min(p.last_sample, in.samples)};
}

// (2.31)–(2.33) and the feet's relative yaw at every sample, from the outputs only.
void expect_limits_hold(const OrientationInput& in, const OrientationPlan& plan) {
  const YawLimits& lim = in.limits;
  const int N = in.samples;
  const double T = in.sample_time;
  ASSERT_EQ(plan.trunk_yaw.size(), N + 1);
  ASSERT_EQ(plan.support_foot_yaw.size(), in.steps.size());
  EXPECT_DOUBLE_EQ(plan.trunk_yaw(0), in.trunk_yaw);
  EXPECT_NEAR(plan.trunk_yaw_rate(0), in.trunk_yaw_rate, 1e-11);
  for (int i = 0; i <= N; ++i) {
    EXPECT_LE(std::abs(plan.trunk_yaw_rate(i)), lim.trunk_foot_yaw_rate + kSlack) << i;  // (2.32)
    EXPECT_LE(std::abs(plan.trunk_yaw_acceleration(i)), lim.trunk_foot_yaw_accel + kSlack) << i;
    if (i < N) {  // mean values over a sample lie within the same bounds
      EXPECT_LE(std::abs(plan.trunk_yaw(i + 1) - plan.trunk_yaw(i)) / T,
                lim.trunk_foot_yaw_rate + kSlack)
          << i;
      EXPECT_LE(std::abs(plan.trunk_yaw_rate(i + 1) - plan.trunk_yaw_rate(i)) / T,
                lim.trunk_foot_yaw_accel + kSlack)
          << i;
    }
  }
  double previous_foot = in.support_foot_yaw;
  std::vector<double> yaws;  // of the supports so far, the current one first
  for (std::size_t k = 0; k <= in.steps.size(); ++k) {
    const double foot = k == 0 ? in.support_foot_yaw : plan.support_foot_yaw[k - 1];
    const auto [first, last] = support_samples(in, k);
    for (int i = first; i <= last; ++i)  // (2.31)
      EXPECT_LE(std::abs(foot - plan.trunk_yaw(i)), lim.trunk_foot_yaw + kSlack)
          << "foot " << k << " sample " << i;
    if (k > 0) {
      const SupportPhase& step = in.steps[k - 1];
      // Points 8, 9: apart by at most max_feet_yaw, and by what one swing over this support
      // at the maximal hip rate (a cubic: peak rate 1.5 Δψ / duration) turns back.
      const double support = (step.last_sample - step.first_sample + 1) * T;
      EXPECT_LE(std::abs(foot - previous_foot), std::min(lim.feet_yaw, support * lim.trunk_foot_yaw_rate / 1.5) + kSlack)
          << "foot " << k;
      // Point 7: over its swing the foot turned at most what the hip rate allows on top of
      // the trunk's fastest rate there.
      // The same foot's yaw before this step: the foot in the air now, or two supports back.
      const std::optional<double> own_previous = k == 1 ? in.other_foot_yaw : std::optional(yaws[k - 2]);
      if (own_previous) {
        const int swing_first = k == 1 ? 0 : in.steps[k - 2].first_sample, swing_last = step.first_sample - 1;
        double trunk_rate = 0.0;
        for (int i = swing_first; i <= swing_last; ++i) trunk_rate = std::max(trunk_rate, std::abs(plan.trunk_yaw_rate(i)));
        EXPECT_LE(std::abs(foot - *own_previous),
                  (swing_last - swing_first) * T * (trunk_rate + lim.trunk_foot_yaw_rate) / 1.5 + kSlack)
            << "foot " << k;
      }
    }
    yaws.push_back(foot);
    previous_foot = foot;
  }
}

TEST(OrientationZeroReference, AllYawsStayAtTheCurrentOnes) {
  OrientationInput in = walking_input(0.0);
  in.trunk_yaw = 0.3;
  in.support_foot_yaw = 0.3;
  const OrientationPlan plan = plan_orientations(in);
  EXPECT_TRUE(plan.feasible);
  EXPECT_EQ(plan.target_yaw_rate, 0.0);
  for (int i = 0; i <= in.samples; ++i) {
    EXPECT_EQ(plan.trunk_yaw(i), 0.3) << i;
    EXPECT_EQ(plan.trunk_yaw_rate(i), 0.0) << i;
    EXPECT_EQ(plan.trunk_yaw_acceleration(i), 0.0) << i;
  }
  for (double foot : plan.support_foot_yaw) EXPECT_EQ(foot, 0.3);
  expect_limits_hold(in, plan);
}

TEST(OrientationZeroReference, PreviewedFeetAlignWithTheStillTrunk) {
  OrientationInput in = walking_input(0.0);
  in.trunk_yaw = 0.3;
  in.support_foot_yaw = 0.1;  // within the limits of the trunk and of the next foot
  const OrientationPlan plan = plan_orientations(in);
  for (int i = 0; i <= in.samples; ++i) EXPECT_EQ(plan.trunk_yaw(i), 0.3);
  for (double foot : plan.support_foot_yaw) EXPECT_DOUBLE_EQ(foot, 0.3);
  expect_limits_hold(in, plan);
}

TEST(OrientationSmallReference, TrunkReachesItAndTheFeetFollow) {
  for (double reference : {0.2, -0.2, 0.35}) {
    const OrientationInput in = walking_input(reference);
    const OrientationPlan plan = plan_orientations(in);
    EXPECT_TRUE(plan.feasible);
    EXPECT_DOUBLE_EQ(plan.target_yaw_rate, reference);
    EXPECT_NEAR(plan.acceleration_end, in.acceleration_duration, 1e-15);
    // The acceleration phase (4 samples) ends at rest in acceleration, then constant rate.
    for (int i = 4; i <= in.samples; ++i) {
      EXPECT_DOUBLE_EQ(plan.trunk_yaw_rate(i), reference) << i;
      EXPECT_EQ(plan.trunk_yaw_acceleration(i), 0.0) << i;
      if (i > 4) {
        EXPECT_NEAR(plan.trunk_yaw(i) - plan.trunk_yaw(i - 1), reference * in.sample_time, 1e-14);
      }
    }
    for (int i = 1; i < 4; ++i) EXPECT_GT(plan.trunk_yaw_rate(i) * reference, 0.0) << i;
    // Feet: the trunk yaw in the middle of their support (samples 7.5 and 15.5).
    EXPECT_NEAR(plan.support_foot_yaw[0], 0.5 * (plan.trunk_yaw(7) + plan.trunk_yaw(8)), 1e-14);
    EXPECT_NEAR(plan.support_foot_yaw[1], 0.5 * (plan.trunk_yaw(15) + plan.trunk_yaw(16)), 1e-14);
    expect_limits_hold(in, plan);
  }
}

TEST(OrientationLargeReference, LimitsHoldAtEverySample) {
  struct Start {
    double yaw, rate, acceleration, support_foot_yaw;
  };
  for (double reference : {0.6, 1.0, 3.0, -2.5, 50.0}) {
    for (const Start& s : {Start{0.0, 0.0, 0.0, 0.0}, Start{1.0, 0.3, 0.5, 0.9},
                           Start{-0.2, -0.4, 0.0, 0.0}, Start{0.0, 0.5, -2.0, 0.2}}) {
      OrientationInput in = walking_input(reference);
      in.trunk_yaw = s.yaw;
      in.trunk_yaw_rate = s.rate;
      in.trunk_yaw_acceleration = s.acceleration;
      in.support_foot_yaw = s.support_foot_yaw;
      const OrientationPlan plan = plan_orientations(in);
      SCOPED_TRACE("reference " + std::to_string(reference) + ", start rate " +
                   std::to_string(s.rate));
      EXPECT_TRUE(plan.feasible);
      expect_limits_hold(in, plan);
      // Reduced if need be (always beyond Δθ̇_max), but still turning the asked way.
      EXPECT_LE(std::abs(plan.target_yaw_rate), std::min(std::abs(reference), 2.0));
      EXPECT_GT(plan.target_yaw_rate * reference, 0.0);
    }
  }
}

TEST(OrientationLargeReference, TighterLimitsAreRespected) {
  OrientationInput in = walking_input(2.0);
  in.limits = {0.2, 0.5, 1.0, 0.15};
  in.acceleration_duration = 0.3;
  const OrientationPlan plan = plan_orientations(in);
  EXPECT_TRUE(plan.feasible);
  expect_limits_hold(in, plan);
  EXPECT_GT(plan.target_yaw_rate, 0.0);
}

TEST(OrientationSwing, TheHipRateLimitsTheLandingYaw) {
  // §2.8.5 point 7: the right foot is in the air at 0.3 rad and lands in 0.3 s (sample 4)
  // while the still trunk wants it at 0. A cubic at rest at both ends peaks at 1.5 Δψ / 0.3 s,
  // so with Δθ̇_max = 0.5 rad/s the foot turns by 0.1 rad at most: it lands at 0.2.
  OrientationInput in = walking_input(0.0);
  in.limits.trunk_foot_yaw_rate = 0.5;
  in.other_foot_yaw = 0.3;
  const OrientationPlan plan = plan_orientations(in);
  EXPECT_TRUE(plan.feasible);
  EXPECT_NEAR(plan.support_foot_yaw[0], 0.2, 1e-12);
  expect_limits_hold(in, plan);
  // With the default 2 rad/s the same swing may turn 0.4 rad: the foot aligns with the trunk.
  in.limits.trunk_foot_yaw_rate = 2.0;
  EXPECT_NEAR(plan_orientations(in).support_foot_yaw[0], 0.0, 1e-12);
  // A foot landing at the next sample has no time to turn: it keeps its yaw.
  in.steps = {{1, 8, Foot::Right}, {9, 16, Foot::Left}};
  EXPECT_DOUBLE_EQ(plan_orientations(in).support_foot_yaw[0], 0.3);
}

TEST(OrientationSwing, FeetStayWithinOneSwingOfAlignment) {
  // Point 9: with a slow hip (0.3 rad/s) and generous self-collision room, a fast turn keeps
  // each foot within 0.8 s · 0.3 / 1.5 = 0.16 rad of the other, so that a single step can
  // always bring the feet parallel for a rectangular double support.
  OrientationInput in = walking_input(0.3);
  in.limits = {0.5, 0.3, 10.0, 1.0};
  const OrientationPlan plan = plan_orientations(in);
  expect_limits_hold(in, plan);
  EXPECT_GT(plan.target_yaw_rate, 0.0);
  EXPECT_LE(std::abs(plan.support_foot_yaw[0] - in.support_foot_yaw), 0.16 + 1e-12);
}

TEST(OrientationLargeReference, InfeasibleStartIsFlagged) {
  OrientationInput in = walking_input(1.0);
  in.trunk_yaw = 0.8;  // already beyond Δθ_max = 0.5 of the support foot
  const OrientationPlan plan = plan_orientations(in);
  EXPECT_FALSE(plan.feasible);
  EXPECT_EQ(plan.target_yaw_rate, 0.0);  // the least turning plan
}

// The inputs one sample later: the trunk's state from the plan, the phases shifted by one.
OrientationInput one_sample_later(const OrientationInput& in, const OrientationPlan& plan) {
  OrientationInput next = in;
  next.trunk_yaw = plan.trunk_yaw(1);
  next.trunk_yaw_rate = plan.trunk_yaw_rate(1);
  next.trunk_yaw_acceleration = plan.trunk_yaw_acceleration(1);
  next.steps.clear();
  std::size_t k = 0;
  if (!in.steps.empty() && in.steps.front().first_sample == 1) {  // that step supports now
    next.support_foot = in.steps.front().foot;
    next.support_foot_yaw = plan.support_foot_yaw.front();
    k = 1;
  }
  for (; k < in.steps.size(); ++k) {
    SupportPhase p = in.steps[k];
    --p.first_sample;
    --p.last_sample;
    next.steps.push_back(p);
  }
  return next;
}

TEST(OrientationReplanning, OneSampleLaterContinuesThePlan) {
  const OrientationInput in = walking_input(0.3);
  const OrientationPlan plan = plan_orientations(in);
  const OrientationInput next_in = one_sample_later(in, plan);
  const OrientationPlan next = plan_orientations(next_in);
  // Mid acceleration phase: the new plan continues it rather than starting a new one.
  EXPECT_NEAR(next.acceleration_end, plan.acceleration_end - in.sample_time, 1e-12);
  for (int i = 0; i < in.samples; ++i) {
    EXPECT_NEAR(next.trunk_yaw(i), plan.trunk_yaw(i + 1), 1e-12) << i;
    EXPECT_NEAR(next.trunk_yaw_rate(i), plan.trunk_yaw_rate(i + 1), 1e-12) << i;
    EXPECT_NEAR(next.trunk_yaw_acceleration(i), plan.trunk_yaw_acceleration(i + 1), 1e-11) << i;
  }
  ASSERT_EQ(next.support_foot_yaw.size(), plan.support_foot_yaw.size());
  for (std::size_t k = 0; k < plan.support_foot_yaw.size(); ++k)
    EXPECT_NEAR(next.support_foot_yaw[k], plan.support_foot_yaw[k], 1e-12) << k;
}

// Over a closed loop of re-plans (each from the previous plan's sample 1, through touchdowns)
// the trunk yaw, rate and acceleration are continuous at every junction and each plan feasible.
TEST(OrientationReplanning, ContinuousAndFeasibleOverManySamples) {
  for (double reference : {0.3, 1.5, -4.0}) {
    OrientationInput in = walking_input(reference);
    OrientationPlan plan = plan_orientations(in);
    for (int sample = 1; sample <= 24; ++sample) {
      OrientationInput next_in = one_sample_later(in, plan);
      if (next_in.steps.size() < 2) {  // append the next step to keep two previewed
        const SupportPhase& last = next_in.steps.back();
        next_in.steps.push_back({last.last_sample + 1, last.last_sample + 8,
                                 last.foot == Foot::Left ? Foot::Right : Foot::Left});
      }
      const OrientationPlan next = plan_orientations(next_in);
      SCOPED_TRACE("reference " + std::to_string(reference) + ", sample " + std::to_string(sample));
      EXPECT_DOUBLE_EQ(next.trunk_yaw(0), plan.trunk_yaw(1));
      EXPECT_NEAR(next.trunk_yaw_rate(0), plan.trunk_yaw_rate(1), 1e-11);
      EXPECT_NEAR(next.trunk_yaw_acceleration(0), plan.trunk_yaw_acceleration(1), 1e-12);
      EXPECT_TRUE(next.feasible);
      expect_limits_hold(next_in, next);
      in = next_in;
      plan = next;
    }
  }
}

// A bad input throws std::invalid_argument (test_support.hpp: message_of, contains).
std::string message_of(const std::function<void()>& f) {
  return testing::invalid_argument_message(f);
}
using testing::contains;

TEST(OrientationInput, BadInputThrowsWithAClearMessage) {
  auto message = [](const std::function<void(OrientationInput&)>& spoil) {
    OrientationInput in = walking_input(0.2);
    spoil(in);
    return message_of([&] { plan_orientations(in); });
  };
  EXPECT_TRUE(contains(message([](auto& in) { in.sample_time = -0.1; }),
                       "plan_orientations: sample time T is -0.1, needs a finite value > 0"));
  EXPECT_TRUE(contains(message([](auto& in) { in.sample_time = kNaN; }), "sample time T is NaN"));
  EXPECT_TRUE(contains(message([](auto& in) { in.sample_time = 0.0; }), "sample time T is 0"));
  EXPECT_TRUE(contains(message([](auto& in) { in.samples = 0; }), "N = 0 samples, needs N >= 1"));
  EXPECT_TRUE(contains(message([](auto& in) { in.trunk_yaw = kNaN; }), "trunk yaw is NaN"));
  EXPECT_TRUE(contains(message([](auto& in) { in.trunk_yaw_rate = kNaN; }), "trunk yaw rate"));
  EXPECT_TRUE(contains(message([](auto& in) { in.reference_yaw_rate = kNaN; }),
                       "reference yaw rate is NaN"));
  EXPECT_TRUE(
      contains(message([](auto& in) { in.support_foot_yaw = kNaN; }), "support foot yaw is NaN"));
  EXPECT_TRUE(
      contains(message([](auto& in) { in.limits.feet_yaw = -1.0; }), "limit feet_yaw is -1"));
  EXPECT_TRUE(contains(message([](auto& in) { in.limits.trunk_foot_yaw_accel = kNaN; }),
                       "limit trunk_foot_yaw_accel is NaN"));
  EXPECT_TRUE(contains(message([](auto& in) { in.steps[0].first_sample = 0; }),
                       "steps[0] (samples 0..11) starts outside the samples 1..16"));
  EXPECT_TRUE(contains(message([](auto& in) { in.steps[1].first_sample = 17; }),
                       "steps[1] (samples 17..19) starts outside"));
  EXPECT_TRUE(contains(message([](auto& in) { in.steps[0].last_sample = 3; }),
                       "steps[0] (samples 4..3) ends before it starts"));
  EXPECT_TRUE(contains(message([](auto& in) { in.steps[1].first_sample = 11; }),
                       "steps[1] (samples 11..19) starts before the previous step ends (sample "
                       "11)"));
}

}  // namespace
}  // namespace stride::walking
