// Realisability of chapter-2 walks on the MuJoCo biped (issue 16, §3.2): the stance the CoM
// offset comes from, single samples that are and are not realisable, and herdt2010 with its CoM
// at 0.814 m (legs too short in double support) against the same walk with a lower CoM.
#include <gtest/gtest.h>

#include <numbers>

#include <Eigen/Geometry>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/realisability.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {
namespace {

using Eigen::Vector3d;

Scenario herdt2010() { return load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml"); }

// A standing sample: CoM above the middle of the feet at the robot's height.
WalkSample standing(const Robot& robot) {
  WalkSample s;
  s.com_height = robot.com_height;
  s.left.position = Vector3d(0.0, 0.5 * robot.feet_distance, 0.0);
  s.right.position = Vector3d(0.0, -0.5 * robot.feet_distance, 0.0);
  return s;
}

TEST(Realisability, TheStanceHasTheCoMAtTheRobotsHeight) {
  const Robot robot = herdt2010().robot;
  RealisabilityCheck check(robot::Biped(), robot);
  ASSERT_TRUE(check.stance_problem().empty()) << check.stance_problem();
  // The waist under the CoM by the offset, legs by IK: MuJoCo's CoM is then at com_height.
  robot::Biped biped;
  robot::BipedConfiguration c;
  c.waist.position = Vector3d(0.0, 0.0, robot.com_height) - check.com_offset();
  const WalkSample s = standing(robot);
  for (robot::Side side : {robot::Side::Left, robot::Side::Right}) {
    robot::Pose ankle;
    ankle.position = (side == robot::Side::Left ? s.left : s.right).position - biped.leg(side).sole_offset;
    const robot::LegIk ik = biped.leg_ik(side, c.waist, ankle);
    ASSERT_EQ(ik.status, robot::IkStatus::Solved) << ik.message;
    (side == robot::Side::Left ? c.left : c.right) = ik.q;
  }
  biped.set_configuration(c);
  EXPECT_NEAR(biped.com().z(), robot.com_height, 1e-9);
  EXPECT_NEAR(biped.sole(robot::Side::Left).position.y(), 0.5 * robot.feet_distance, 1e-9);
  EXPECT_TRUE(check.check(s).realisable);
  std::cout << "[ info     ] CoM − waist " << check.com_offset().transpose() << " m, knee "
            << c.left(3) * 180 / std::numbers::pi << " deg standing at " << robot.com_height << " m\n";
}

TEST(Realisability, FarFeetAreUnreachableTurnedFeetBreakAJointRange) {
  const Robot robot = herdt2010().robot;
  const RealisabilityCheck check(robot::Biped(), robot);
  WalkSample far = standing(robot);
  far.com(0) = 0.4;  // the CoM 0.4 m ahead of both feet
  const SampleRealisability a = check.check(far);
  EXPECT_FALSE(a.realisable);
  EXPECT_TRUE(a.unreachable);
  EXPECT_NE(a.reason.find("left leg reaches 0.0000 to 0.6000 m"), std::string::npos) << a.reason;

  WalkSample turned = standing(robot);
  turned.left.yaw = 1.0;  // 57° outwards, beyond the left hip yaw's 30°
  const SampleRealisability b = check.check(turned);
  EXPECT_FALSE(b.realisable);
  EXPECT_FALSE(b.unreachable);
  EXPECT_GT(b.limit_violation, 0.4);
  EXPECT_NE(b.reason.find("left hip_yaw"), std::string::npos) << b.reason;

  Robot tall = robot;
  tall.com_height = 1.2;  // no leg of 0.6 m stands that high
  const RealisabilityCheck cannot_stand(robot::Biped(), tall);
  EXPECT_NE(cannot_stand.stance_problem().find("the biped cannot stand with its CoM at 1.200 m"), std::string::npos)
      << cannot_stand.stance_problem();
  EXPECT_FALSE(cannot_stand.check(standing(tall)).realisable);
}

// §3.2's point, on this biped: herdt2010 at its 0.814 m is realisable (the biped's CoM sits
// where HRP-2's does in its half-sitting posture), but 3.6 cm higher the legs are too short in
// double support, where the CoM lies between feet a stride apart.
TEST(Realisability, Herdt2010IsRealisableAHigherCoMAsksForLongerLegs) {
  Scenario high = herdt2010();
  high.robot.com_height = 0.85;
  const WalkResult at_850 = simulate_walk(high);
  const WalkMetrics& m = at_850.metrics;
  int counted = 0;
  for (const WalkSample& s : at_850.samples) counted += s.realisable ? 0 : 1;
  EXPECT_EQ(counted, m.unrealisable_samples);
  EXPECT_GT(m.unrealisable_samples, 0);
  EXPECT_EQ(m.unreachable_samples, m.unrealisable_samples) << "legs too short, not a joint range";
  EXPECT_NE(m.first_unrealisable_reason.find("m from the hip"), std::string::npos) << m.first_unrealisable_reason;
  std::cout << "[ info     ] herdt2010 at 0.85 m: " << m.unrealisable_samples << " of " << at_850.samples.size()
            << " samples not realisable, the first at " << m.first_unrealisable_time << " s\n";

  const WalkResult at_814 = simulate_walk(herdt2010());
  EXPECT_TRUE(at_814.metrics.survived());
  EXPECT_EQ(at_814.metrics.unrealisable_samples, 0) << at_814.metrics.first_unrealisable_reason;
}

}  // namespace
}  // namespace stride::walking
