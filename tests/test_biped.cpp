// The MuJoCo biped (issue 16): the shipped MJCF's stated numbers, and the analytic leg IK
// against MuJoCo's forward kinematics — round trips to 1e-9 over random configurations within
// the joint ranges, and "unreachable" / "outside joint limits" with messages naming why.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include <stride/robot/biped.hpp>

namespace stride::robot {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

Matrix3d random_rotation(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3d axis = Vector3d(u(rng), u(rng), u(rng)).normalized();
  return Eigen::AngleAxisd(max_angle * u(rng), axis).toRotationMatrix();
}

// Random angles within each range, `margin` [rad] inside its ends.
LegAngles random_angles(const LegGeometry& g, std::mt19937& rng, double margin) {
  LegAngles q;
  for (int k = 0; k < 6; ++k) {
    std::uniform_real_distribution<double> u(g.limits[k].first + margin, g.limits[k].second - margin);
    q(k) = u(rng);
  }
  return q;
}

TEST(Biped, TheShippedModelHasTheStatedNumbers) {
  const Biped biped;
  EXPECT_NEAR(biped.total_mass(), 58.0, 1e-12);
  for (Side side : {Side::Left, Side::Right}) {
    EXPECT_NEAR(biped.leg_mass(side), 8.7, 1e-12) << to_string(side);
    const LegGeometry& g = biped.leg(side);
    EXPECT_NEAR(g.thigh, 0.30, 1e-12);
    EXPECT_NEAR(g.shank, 0.30, 1e-12);
    EXPECT_NEAR(g.sole_offset.z(), -0.105, 1e-12);
    EXPECT_NEAR(g.hip_offset.y(), side == Side::Left ? 0.06 : -0.06, 1e-12);
    EXPECT_NEAR(g.limits[3].first, 0.0, 1e-12);  // the knee flexes one way
    EXPECT_NEAR(g.limits[3].second, 150 * kDeg, 1e-12);
  }
  EXPECT_NEAR(2 * biped.leg_mass(Side::Left) / biped.total_mass(), 0.30, 1e-12) << "§3.6.2: legs about 30 %";
  // The right leg mirrors the left: its yaw, roll and ankle-roll ranges are the left's negated.
  for (int k : {0, 1, 5}) {
    EXPECT_NEAR(biped.leg(Side::Right).limits[k].first, -biped.leg(Side::Left).limits[k].second, 1e-12);
    EXPECT_NEAR(biped.leg(Side::Right).limits[k].second, -biped.leg(Side::Left).limits[k].first, 1e-12);
  }
}

TEST(Biped, StandingStraightPutsTheSolesOnTheGroundAndTheComAboveThem) {
  Biped biped;
  BipedConfiguration c;
  c.waist.position = Vector3d(0.0, 0.0, 0.705);  // the legs' length: 0.30 + 0.30 + 0.105
  biped.set_configuration(c);
  for (Side side : {Side::Left, Side::Right}) {
    EXPECT_NEAR(biped.sole(side).position.z(), 0.0, 1e-12);
    EXPECT_TRUE(biped.sole(side).rotation.isIdentity(1e-12));
  }
  // The CoM from the MJCF's own numbers: trunk 40.6 kg at 0.705 + 0.356; per leg the hip links
  // (0.8 kg at 0.705), thigh 4.0 at 0.555, shank 2.4 at 0.255, ankle link 0.3 at 0.105, foot
  // 0.9 at 0.015 (x −0.035) and toe 0.3 at 0.01 (x 0.0386 + 0.035).
  const double z = (40.6 * 1.061 + 2 * (0.8 * 0.705 + 4.0 * 0.555 + 2.4 * 0.255 + 0.3 * 0.105 + 0.9 * 0.015 + 0.3 * 0.01)) / 58.0;
  const double x = 2 * (0.9 * -0.035 + 0.3 * (0.0386 + 0.035)) / 58.0;
  const Vector3d com = biped.com();
  EXPECT_NEAR(com.x(), x, 1e-12);
  EXPECT_NEAR(com.y(), 0.0, 1e-12) << "mirrored legs";
  EXPECT_NEAR(com.z(), z, 1e-12);
}

TEST(Biped, LegIkInvertsMujocosForwardKinematics) {
  Biped biped;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    BipedConfiguration c;
    c.waist.position = Vector3d(u(rng), u(rng), 0.7 + 0.1 * u(rng));
    c.waist.rotation = random_rotation(rng, 0.5);
    // Away from the knee's stretched end, where the angles are ill-conditioned (q4 from an acos).
    c.left = random_angles(biped.leg(Side::Left), rng, 1e-3);
    c.right = random_angles(biped.leg(Side::Right), rng, 1e-3);
    c.left(3) = std::max(c.left(3), 5 * kDeg);
    c.right(3) = std::max(c.right(3), 5 * kDeg);
    biped.set_configuration(c);
    for (Side side : {Side::Left, Side::Right}) {
      const Pose ankle = biped.ankle(side);
      const LegIk ik = biped.leg_ik(side, c.waist, ankle);
      const LegAngles& expected = side == Side::Left ? c.left : c.right;
      ASSERT_EQ(ik.status, IkStatus::Solved) << trial << " " << to_string(side) << ": " << ik.message;
      EXPECT_LT((ik.q - expected).cwiseAbs().maxCoeff(), 1e-9) << trial << " " << to_string(side) << "\n"
                                                                << ik.q.transpose() << "\n" << expected.transpose();
      ++solved;
    }
    // And the forward kinematics of the IK's angles lands on the target, to 1e-9.
    BipedConfiguration back = c;
    back.left = biped.leg_ik(Side::Left, c.waist, biped.ankle(Side::Left)).q;
    back.right = biped.leg_ik(Side::Right, c.waist, biped.ankle(Side::Right)).q;
    const Pose left = biped.ankle(Side::Left), right = biped.ankle(Side::Right);
    biped.set_configuration(back);
    EXPECT_LT((biped.ankle(Side::Left).position - left.position).norm(), 1e-9);
    EXPECT_LT((biped.ankle(Side::Right).position - right.position).norm(), 1e-9);
    EXPECT_LT((biped.ankle(Side::Left).rotation - left.rotation).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((biped.ankle(Side::Right).rotation - right.rotation).cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_EQ(solved, 600);
}

TEST(Biped, TargetsOutOfReachAreUnreachable) {
  const Biped biped;
  Pose waist;
  waist.position = Vector3d(0.0, 0.0, 0.8);
  Pose ankle;
  ankle.position = Vector3d(0.0, 0.06, 0.8 - 0.601);  // 1 mm beyond the stretched leg
  const LegIk far = biped.leg_ik(Side::Left, waist, ankle);
  EXPECT_EQ(far.status, IkStatus::Unreachable);
  EXPECT_NE(far.message.find("the ankle is 0.6010 m from the hip; the left leg reaches 0.0000 to 0.6000 m"), std::string::npos)
      << far.message;
  ankle.position.z() = 0.8 - 0.599;  // 1 mm inside: reachable
  EXPECT_EQ(biped.leg_ik(Side::Left, waist, ankle).status, IkStatus::Solved);
  ankle.position = Vector3d(std::nan(""), 0.0, 0.0);
  EXPECT_EQ(biped.leg_ik(Side::Left, waist, ankle).status, IkStatus::Unreachable);
}

TEST(Biped, TargetsNeedingAJointBeyondItsRangeAreNamed) {
  const Biped biped;
  Pose waist;
  waist.position = Vector3d(0.0, 0.0, 0.8);
  // The ankle 0.2 m below the hip: the knee would flex to ~141°, within its 150°...
  Pose ankle;
  ankle.position = Vector3d(0.0, -0.06, 0.6);
  EXPECT_EQ(biped.leg_ik(Side::Right, waist, ankle).status, IkStatus::Solved);
  // ... 0.1 m below: ~161°, beyond it.
  ankle.position.z() = 0.7;
  const LegIk knee = biped.leg_ik(Side::Right, waist, ankle);
  EXPECT_EQ(knee.status, IkStatus::OutsideJointLimits);
  EXPECT_NE(knee.message.find("right knee at 160.81 deg is outside its range [0.0, 150.0] deg"), std::string::npos) << knee.message;
  EXPECT_NEAR(knee.limit_violation, (160.81 - 150.0) * kDeg, 1e-3);
  // A foot turned 60° outwards: the left hip yaw reaches only 30°.
  ankle.position = Vector3d(0.0, 0.06, 0.3);
  ankle.rotation = Eigen::AngleAxisd(60 * kDeg, Vector3d::UnitZ()).toRotationMatrix();
  const LegIk yaw = biped.leg_ik(Side::Left, waist, ankle);
  EXPECT_EQ(yaw.status, IkStatus::OutsideJointLimits);
  EXPECT_NE(yaw.message.find("left hip_yaw at 60.00 deg"), std::string::npos) << yaw.message;
}

TEST(Biped, ABadModelFileIsNamed) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stride_biped_test";
  std::filesystem::create_directories(dir);
  try {
    Biped missing(dir / "no_such_file.xml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load the biped model " + (dir / "no_such_file.xml").string()), std::string::npos)
        << e.what();
  }
  const std::filesystem::path broken = dir / "broken.xml";
  std::ofstream(broken) << "<mujoco><worldbody><body name=\"waist\">";
  EXPECT_THROW(Biped{broken}, std::runtime_error);
  // Well-formed MJCF without the legs: names what is missing.
  const std::filesystem::path legless = dir / "legless.xml";
  std::ofstream(legless) << "<mujoco><worldbody><body name=\"waist\"><freejoint name=\"root\"/>"
                            "<geom type=\"box\" size=\"0.1 0.1 0.1\" mass=\"1\"/></body></worldbody></mujoco>";
  try {
    Biped no_legs(legless);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("legless.xml: the biped model has no joint 'left_hip_yaw'"), std::string::npos) << e.what();
  }
}

// The sole and the toe segment as read from the heel and toe boxes of the shipped MJCF: a sole
// of 0.2172 × 0.138 m about its centre, a toe segment 0.07 m long ahead of the joint.
TEST(Biped, TheSoleAndToeRectanglesComeFromTheModelsBoxes) {
  const Biped biped;
  for (Side side : {Side::Left, Side::Right}) {
    const LegGeometry& g = biped.leg(side);
    EXPECT_NEAR(g.sole.x_min, -0.1086, 1e-12);
    EXPECT_NEAR(g.sole.x_max, 0.1086, 1e-12);
    EXPECT_NEAR(g.sole.y_min, -0.069, 1e-12);
    EXPECT_NEAR(g.sole.y_max, 0.069, 1e-12);
    EXPECT_NEAR(g.toe.x_min, 0.0, 1e-12);
    EXPECT_NEAR(g.toe.x_max, 0.07, 1e-12);
  }
}

// A model whose toe or sole does not have the structure the contacts assume is named.
TEST(Biped, ABadToeOrSoleIsNamed) {
  std::ifstream in(Biped::default_model());
  std::stringstream text;
  text << in.rdbuf();
  const std::string shipped = text.str();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "stride_biped_test";
  std::filesystem::create_directories(dir);
  const auto message = [&](const std::string& from, const std::string& to) {
    std::string changed = shipped;
    const std::size_t at = changed.find(from);
    if (at == std::string::npos) return std::string("'") + from + "' not in the model";
    changed.replace(at, from.size(), to);
    const std::filesystem::path file = dir / "changed.xml";
    std::ofstream(file) << changed;
    try {
      Biped b(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("<joint name=\"left_toe\" axis=\"0 -1 0\"", "<joint name=\"left_toe\" axis=\"0 1 0\"")
                .find("left leg toe joint does not turn about -y"), std::string::npos);
  EXPECT_NE(message("<geom name=\"left_heel\" type=\"box\" pos=\"-0.035 0 -0.095\"",
                    "<geom name=\"left_heel\" type=\"box\" pos=\"-0.035 0 -0.085\"")
                .find("geom left_heel does not rest on the sole's plane"), std::string::npos);
  EXPECT_NE(message("<geom name=\"right_toe\" type=\"box\"", "<geom name=\"right_toe\" type=\"sphere\"")
                .find("geom right_toe is not a box"), std::string::npos);
}

}  // namespace
}  // namespace stride::robot
