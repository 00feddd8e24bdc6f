// The multibody truth (issue 17): the plan in continuous time, the split of the ground's wrench
// between the feet, MuJoCo's inverse dynamics against the rigid-body CoP formula (3.32), and
// the truth of walks — the point mass's CoP error grows with speed, the energy criteria
// (3.24)–(3.25) are those of the torques and rates.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include <stride/robot/biped.hpp>
#include <stride/robot/inverse_dynamics.hpp>
#include <stride/robot/reachable_set.hpp>
#include <stride/robot/wrench_split.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/realisability.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/walk_plan.hpp>

namespace stride::walking {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// ---- the plan -------------------------------------------------------------------------------

TEST(WalkPlan, ReproducesTheCoMCubicUnderConstantJerkAndRampsTheToe) {
  // Three samples 0.1 s apart of a CoM under jerk 3 m/s³ on x, a foot whose toe turns and one
  // that lifts.
  const double T = 0.1, jerk = 3.0;
  std::vector<WalkSample> samples(3);
  for (int i = 0; i < 3; ++i) {
    const double t = i * T;
    WalkSample& s = samples[static_cast<std::size_t>(i)];
    s.t = t;
    s.com << 0.1 + 0.2 * t + 0.5 * 0.4 * t * t + jerk * t * t * t / 6, 0.2 + 0.4 * t + 0.5 * jerk * t * t,
        0.4 + jerk * t, 0, 0, 0;
    s.com_height = 0.8;
    s.left.toe_angle = i == 1 ? 0.3 : 0.0;
    s.right.position.z() = i == 2 ? 0.01 : 0.0;  // the right foot lifts in the second interval
  }
  const WalkPlan plan(samples, T);
  for (double t : {0.0, 0.013, 0.05, 0.099, 0.1, 0.17}) {
    const PlanPoint p = plan.at(t);
    EXPECT_NEAR(p.com.x(), 0.1 + 0.2 * t + 0.2 * t * t + jerk * t * t * t / 6, 1e-14) << t;
    EXPECT_NEAR(p.com_velocity.x(), 0.2 + 0.4 * t + 0.5 * jerk * t * t, 1e-13) << t;
    EXPECT_NEAR(p.com_acceleration.x(), 0.4 + jerk * t, 1e-11) << t;
    EXPECT_DOUBLE_EQ(p.com.z(), 0.8);
  }
  // The toe: its sample values, zero rate and acceleration there, monotone in between.
  EXPECT_DOUBLE_EQ(plan.at(0.1).left.toe_angle, 0.3);
  EXPECT_NEAR(plan.at(0.1).left.toe_rate, 0.0, 1e-12);
  EXPECT_NEAR(plan.at(0.1).left.toe_acceleration, 0.0, 1e-9);
  EXPECT_NEAR(plan.at(0.05).left.toe_angle, 0.15, 1e-12);
  double previous = 0.0;
  for (int i = 1; i < 10; ++i) {  // rising monotonically towards the sample's angle
    const double t = 0.01 * i;
    EXPECT_GT(plan.at(t).left.toe_angle, previous) << t;
    EXPECT_GT(plan.at(t).left.toe_rate, 0.0) << t;
    previous = plan.at(t).left.toe_angle;
  }
  EXPECT_TRUE(plan.at(0.05).right_on_ground);
  EXPECT_FALSE(plan.at(0.15).right_on_ground);
  EXPECT_THROW(WalkPlan(samples, 0.2), std::invalid_argument);
  const std::vector<WalkSample> one = {samples[0]};
  EXPECT_THROW(WalkPlan(one, T), std::invalid_argument);
}

// ---- the split ------------------------------------------------------------------------------

robot::ContactPatch sole_at(double x, double y) {
  robot::ContactPatch p;
  p.origin = Vector3d(x, y, 0.0);
  p.rectangle = {-0.1, 0.1, -0.06, 0.06};
  return p;
}

// The ground's wrench for weight W acting through the point (x, y) on the ground, with a
// horizontal force and a yaw moment.
void wrench_through(double W, double x, double y, Vector3d& force, Vector3d& moment) {
  force = Vector3d(12.0, -5.0, W);
  moment = Vector3d(x, y, 0.0).cross(force) + Vector3d(0.0, 0.0, 1.5);
}

TEST(WrenchSplit, SumsToTheTotalAndKeepsEachFootsCoPInItsSole) {
  robot::WrenchSplit split;
  const robot::ContactPatch left = sole_at(0.0, 0.1), right = sole_at(0.05, -0.1);
  Vector3d F, M;
  for (const Vector2d& cop : {Vector2d(0.02, 0.0), Vector2d(0.0, 0.09), Vector2d(0.1, -0.13), Vector2d(-0.05, 0.03)}) {
    wrench_through(580.0, cop.x(), cop.y(), F, M);
    const auto& r = split.split(F, M, left, &right);
    ASSERT_TRUE(r.supported) << cop.transpose();
    const robot::ContactPatch* patch[2] = {&left, &right};
    Vector3d f = Vector3d::Zero(), m = Vector3d::Zero();
    for (int i = 0; i < 2; ++i) {
      f += r.feet[i].force;
      m += r.feet[i].moment + patch[i]->origin.cross(r.feet[i].force);
      EXPECT_GE(r.feet[i].force.z(), -1e-9);
      if (r.feet[i].force.z() > 1e-6) {
        EXPECT_GE(robot::rectangle_margin(patch[i]->rectangle, robot::patch_cop(*patch[i], r.feet[i])), -1e-9);
      }
    }
    EXPECT_LT((f - F).norm(), 1e-9 * F.norm());
    EXPECT_LT((m - M).norm(), 1e-9 * M.norm());
  }
  // Midway between the soles the feet share the weight equally (the rule's symmetry); over one
  // sole's origin that foot carries nearly all of it (moments cost 1/ℓ²: the lever rule).
  const robot::ContactPatch a = sole_at(0.0, 0.1), b = sole_at(0.0, -0.1);
  F = Vector3d(0, 0, 580.0), M = Vector3d::Zero();
  const auto& even = split.split(F, M, a, &b);
  EXPECT_NEAR(even.feet[0].force.z(), 290.0, 1e-6);
  EXPECT_NEAR(even.feet[1].force.z(), 290.0, 1e-6);
  M = Vector3d(0.0, 0.1, 0.0).cross(F);
  const auto& over_left = split.split(F, M, a, &b);
  EXPECT_GT(over_left.feet[0].force.z(), 0.99 * 580.0);
}

TEST(WrenchSplit, ACoPOutsideBothSolesIsNotSupportedButStillSums) {
  robot::WrenchSplit split;
  const robot::ContactPatch left = sole_at(0.0, 0.1), right = sole_at(0.0, -0.1);
  Vector3d F, M;
  wrench_through(580.0, 0.15, 0.0, F, M);  // 5 cm ahead of both soles
  const auto& r = split.split(F, M, left, &right);
  EXPECT_FALSE(r.supported);
  const Vector3d f = r.feet[0].force + r.feet[1].force;
  const Vector3d m = r.feet[0].moment + left.origin.cross(r.feet[0].force) + r.feet[1].moment +
                     right.origin.cross(r.feet[1].force);
  EXPECT_LT((f - F).norm(), 1e-9 * F.norm());
  EXPECT_LT((m - M).norm(), 1e-9 * M.norm());
  // Single support: the foot takes the wrench; supported iff its CoP is on its sole.
  wrench_through(580.0, 0.05, 0.12, F, M);
  EXPECT_TRUE(split.split(F, M, left).supported);
  wrench_through(580.0, 0.12, 0.1, F, M);
  EXPECT_FALSE(split.split(F, M, left).supported);
  EXPECT_NEAR(robot::rectangle_margin(left.rectangle, robot::patch_cop(left, split.split(F, M, left).feet[0])), -0.02,
              1e-12);
}

// ---- the inverse dynamics -------------------------------------------------------------------

// The biped standing still on its flat soles, CoM 0.814 m above the feet's middle, feet 0.2 m
// apart: ten control samples, 0.1 s apart.
WalkResult standing_still() {
  WalkResult walk;
  for (int i = 0; i < 10; ++i) {
    WalkSample s;
    s.t = 0.1 * i;
    s.com_height = 0.814;
    s.left.position = Vector3d(0.0, 0.1, 0.0);
    s.right.position = Vector3d(0.0, -0.1, 0.0);
    walk.samples.push_back(s);
  }
  return walk;
}

Robot standing_robot() {
  Robot r;  // herdt2010's: CoM 0.814 m, feet 0.2 m apart
  return r;
}

Vector3d default_offset() { return robot::load_reachable_set(Reachability{}.reachable_set_file()).com_offset; }

TEST(MultibodyTruth, StandingStillTheGroundCarriesTheWeightUnderTheCoM) {
  const WalkResult walk = standing_still();
  robot::Biped biped;
  const MultibodyTruth truth = multibody_truth(walk, 0.1, 9.81, default_offset(), biped);
  ASSERT_EQ(truth.summary.samples, 90);  // the 9 intervals between 10 samples, 10 each
  EXPECT_EQ(truth.summary.unreachable_samples, 0);
  EXPECT_EQ(truth.summary.unsupported_samples, 0);
  for (const TruthSample& s : truth.samples) {
    EXPECT_NEAR(s.force.z(), biped.total_mass() * 9.81, 1e-6);
    EXPECT_LT((s.cop - s.com.head<2>()).norm(), 1e-9) << "at rest the CoP is below the CoM";
    EXPECT_LT((s.cop - s.cop_bodies).norm(), 1e-9);
    EXPECT_LT(s.rates.norm(), 1e-9);
    EXPECT_NEAR(s.feet[0].force.z(), s.feet[1].force.z(), 1e-6) << "a symmetric stance shares the weight";
  }
  EXPECT_NEAR(truth.summary.joint_work, 0.0, 1e-9) << "(3.25): no joint moves";
  EXPECT_GT(truth.summary.torque_squared, 0.0) << "(3.24): the knees hold the bent legs";
}

Scenario forward_walk(double speed, FeasibilityScheme scheme) {
  Scenario s = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml");
  s.duration = 6.0;
  s.reachability.constraints = scheme;
  s.references = {ReferenceSegment{}, ReferenceSegment{0.8, speed, 0.0, 0.0}};
  s.pushes.clear();
  return s;
}

TEST(MultibodyTruth, TheInverseDynamicsCoPIsTheRigidBodyFormulaOfTheBodiesMotions) {
  const Scenario scenario = forward_walk(0.4, FeasibilityScheme::ComPolyhedronToes);
  const WalkResult walk = simulate_walk(scenario);
  ASSERT_EQ(walk.metrics.unrealisable_samples, 0);
  robot::Biped biped;
  const MultibodyTruth truth = multibody_truth(walk, scenario.horizon.sample_time, scenario.robot.gravity, default_offset(), biped);
  EXPECT_EQ(truth.summary.unreachable_samples, 0);
  // MuJoCo's recursive Newton–Euler against (3.32) from the bodies' kinematics alone; the
  // difference is that of the differences in time (h = 1 ms, fourth order).
  EXPECT_LT(truth.summary.cop_formula_error_max, 1e-6);
  int toe_contacts = 0, double_supports = 0;
  for (const TruthSample& s : truth.samples) {
    toe_contacts += (s.contacts[0] == robot::FootContact::Toe) + (s.contacts[1] == robot::FootContact::Toe);
    double_supports += s.contacts[0] != robot::FootContact::None && s.contacts[1] != robot::FootContact::None;
  }
  EXPECT_GT(toe_contacts, 0) << "the walk turns its toes";
  EXPECT_GT(double_supports, 0);
  std::cout << "[ info     ] 0.4 m/s with toes: CoP (3.32) vs inverse dynamics " << truth.summary.cop_formula_error_max
            << " m; point-mass CoP error mean " << truth.summary.cop_error_mean << ", max "
            << truth.summary.cop_error_max << " m; multibody CoM vs plan " << truth.summary.com_error_max
            << " m; min margin " << truth.summary.min_margin << " m; (3.24) " << truth.summary.torque_squared
            << " N²m²s, (3.25) " << truth.summary.joint_work << " J\n";
}

TEST(MultibodyTruth, TheFeetsWrenchesBalanceTheFreeJointAndTheToeCarriesTheLoadOnTheToe) {
  const Scenario scenario = forward_walk(0.4, FeasibilityScheme::ComPolyhedronToes);
  const WalkResult walk = simulate_walk(scenario);
  robot::Biped biped;
  const MultibodyTruth truth = multibody_truth(walk, scenario.horizon.sample_time, scenario.robot.gravity, default_offset(), biped);
  const double weight = biped.total_mass() * scenario.robot.gravity;
  EXPECT_LT(truth.summary.root_residual_max, 1e-9 * weight) << "the free joint needs nothing beyond the feet";
  // In single support the toe joint of the stance foot carries the body when the heel is up. With
  // the sole flat it holds only the toe segment's weight while the CoP is behind the joint, and
  // F^z times the CoP's distance ahead of it otherwise (the segment under the CoP takes the load).
  const double toe_joint = biped.leg(robot::Side::Left).toe_offset.x() - biped.leg(robot::Side::Left).sole_offset.x();
  const double toe_weight = 0.3 * 9.81 * 0.07;  // the segment's mass, at most its length away
  double on_toe = 0.0, flat_behind = 0.0, flat_ahead_error = 0.0;
  int flat_ahead = 0;
  for (const TruthSample& s : truth.samples)
    for (int foot = 0; foot < 2; ++foot) {
      if (s.contacts[1 - foot] != robot::FootContact::None) continue;
      const double toe = std::abs(s.torques(12 + foot));
      if (s.contacts[foot] == robot::FootContact::Toe) on_toe = std::max(on_toe, toe);
      if (s.contacts[foot] != robot::FootContact::Sole) continue;
      const robot::FootWrench& w = s.feet[static_cast<std::size_t>(foot)];
      const double ahead = -w.moment.y() / w.force.z() - toe_joint;  // the walk is straight: world = foot frame
      if (ahead <= 0.0) {
        flat_behind = std::max(flat_behind, toe);
      } else {
        ++flat_ahead;
        flat_ahead_error = std::max(flat_ahead_error, std::abs(toe - w.force.z() * ahead));
      }
    }
  EXPECT_GT(on_toe, 5.0);
  EXPECT_LT(flat_behind, toe_weight);
  EXPECT_GT(flat_ahead, 0);
  EXPECT_LT(flat_ahead_error, toe_weight + 0.5) << "the toe segment's own weight and inertia";
  std::cout << "[ info     ] stance toe torque: on the toe up to " << on_toe << " N m, flat behind the joint up to "
            << flat_behind << " N m; ahead of it within " << flat_ahead_error << " N m of F^z d\n";
}

// A turning walk (the waist yawed up to 2 rad): the waist's angular rates and the free joint's
// frames are right when the CoP of the inverse dynamics is still that of (3.32) and the feet's
// wrenches still balance the free joint.
TEST(MultibodyTruth, OnATurningWalkTheFramesStayConsistent) {
  Scenario scenario = forward_walk(0.2, FeasibilityScheme::ComPolyhedron);
  scenario.references.back().wz = 0.3;
  const WalkResult walk = simulate_walk(scenario);
  double largest_yaw = 0.0;
  for (const WalkSample& s : walk.samples) largest_yaw = std::max(largest_yaw, std::abs(s.trunk_yaw));
  ASSERT_GT(largest_yaw, 1.0);
  robot::Biped biped;
  const MultibodyTruth truth = multibody_truth(walk, scenario.horizon.sample_time, scenario.robot.gravity, default_offset(), biped);
  EXPECT_LT(truth.summary.cop_formula_error_max, 1e-6);
  EXPECT_LT(truth.summary.root_residual_max, 1e-9 * biped.total_mass() * 9.81);
}

// The joint ranges bound the IK; they exert no force: a knee bent past its straight end needs
// the torque a gravity field gives it there, continuous across the range's edge.
TEST(MultibodyTruth, JointRangesExertNoForce) {
  robot::Biped biped;
  robot::InverseDynamics dynamics;
  const RealisabilityCheck stance(robot::Biped(), standing_robot());
  double knee[2] = {0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    robot::BipedConfiguration q = stance.stance();
    q.right(3) = side == 0 ? 0.01 : -0.01;  // the right knee just inside, just past its range [0, 150°]
    biped.set_motion(q, {}, {});
    knee[side] = dynamics.compute(biped, {robot::FootContact::Sole, robot::FootContact::None}).torques(9);
  }
  EXPECT_NEAR(knee[0], knee[1], 1.0);
}

TEST(MultibodyTruth, ThePointMassCoPErrsMoreAtHigherSpeed) {
  double slow = 0.0, fast = 0.0;
  for (double speed : {0.2, 0.5}) {
    const Scenario scenario = forward_walk(speed, FeasibilityScheme::ComPolyhedron);
    const WalkResult walk = simulate_walk(scenario);
    robot::Biped biped;
    const MultibodyTruth truth =
        multibody_truth(walk, scenario.horizon.sample_time, scenario.robot.gravity, default_offset(), biped);
    (speed < 0.3 ? slow : fast) = truth.summary.cop_error_max;
    EXPECT_EQ(truth.summary.unreachable_samples, 0);
    EXPECT_GT(truth.summary.joint_work, 0.0);
  }
  EXPECT_GT(fast, slow);
  std::cout << "[ info     ] point-mass CoP error max: 0.2 m/s " << slow << " m, 0.5 m/s " << fast << " m\n";
}

TEST(MultibodyTruth, SettingsThatDoNotFitTheWalkAreNamed) {
  const WalkResult walk = standing_still();
  robot::Biped biped;
  const auto message = [&](const WalkResult& w, const TruthSettings& settings) {
    try {
      multibody_truth(w, 0.1, 9.81, default_offset(), biped, settings);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TruthSettings bad;
  bad.sample_time = 0.03;
  EXPECT_NE(message(walk, bad).find("sample_time 0.030000 s does not divide the control period"), std::string::npos)
      << message(walk, bad);
  bad.sample_time = 0.01;
  bad.difference_step = 0.005;
  EXPECT_NE(message(walk, bad).find("difference_step 0.005000 s must be positive"), std::string::npos)
      << message(walk, bad);
  WalkResult one = walk;
  one.samples.resize(1);
  EXPECT_NE(message(one, {}).find("at least two samples"), std::string::npos) << message(one, {});
  WalkResult flying = walk;  // both feet in the air, moving
  for (WalkSample& s : flying.samples) {
    s.left.position.z() = s.right.position.z() = 0.1;
    s.left.velocity.x() = s.right.velocity.x() = 0.1;
  }
  EXPECT_NE(message(flying, {}).find("no foot is on the ground at t = 0.005"), std::string::npos) << message(flying, {});
}

}  // namespace
}  // namespace stride::walking
