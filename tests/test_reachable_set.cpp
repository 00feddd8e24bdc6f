// The conservative reachable-set polygons (3.4) of §3.2 on the MuJoCo biped (issue 16): points
// sampled inside a band's polygon are reachable by the leg's IK at every height of the band.
#include <gtest/gtest.h>

#include <random>

#include <stride/robot/reachable_set.hpp>
#include <stride/walking/realisability.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::robot {
namespace {

Eigen::Vector3d herdt2010_com_offset() {
  const walking::Scenario s = walking::load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml");
  return walking::RealisabilityCheck(Biped(), s.robot).com_offset();
}

TEST(ReachableSet, PointsInsideTheBandsPolygonAreReachableAtEveryHeight) {
  const Biped biped;
  const Eigen::Vector3d offset = herdt2010_com_offset();
  ReachableSetOptions options;
  options.resolution = 0.004;
  for (Side side : {Side::Left, Side::Right}) {
    const ReachablePolygon polygon = reachable_polygon(biped, side, 0.76, 0.80, offset, options);
    ASSERT_EQ(polygon.normals.size(), 10u);
    // Random points inside, one grid step in from every face, at random heights of the band.
    ReachablePolygon inner = polygon;
    for (double& b : inner.offsets) b -= options.resolution;
    std::mt19937 rng(side == Side::Left ? 1 : 2);
    std::uniform_real_distribution<double> u(-0.4, 0.4), z(0.76, 0.80);
    int inside = 0;
    double forward = 0.0;
    for (int trial = 0; trial < 20000 && inside < 2000; ++trial) {
      const Eigen::Vector2d d(u(rng), u(rng));
      if (!inner.contains(d)) continue;
      ++inside;
      forward = std::max(forward, d.x());
      const double height = z(rng);
      EXPECT_TRUE(leg_reaches(biped, side, d, height, offset)) << to_string(side) << " d = " << d.transpose() << " z = " << height;
    }
    EXPECT_GE(inside, 500) << "the polygon is not trivially small";
    EXPECT_GT(forward, 0.08) << "the CoM may lie at least 8 cm ahead of the foot";
    std::cout << "[ info     ] " << to_string(side) << " leg, CoM in [0.76, 0.80] m: up to " << forward
              << " m ahead of the foot\n";
  }
  // The right leg's polygon mirrors the left one's (y → −y), to the grid's resolution.
  const ReachablePolygon left = reachable_polygon(biped, Side::Left, 0.76, 0.80, offset, options);
  const ReachablePolygon right = reachable_polygon(biped, Side::Right, 0.76, 0.80, offset, options);
  for (std::size_t i = 0; i < left.normals.size(); ++i) {
    const Eigen::Vector2d mirrored(left.normals[i].x(), -left.normals[i].y());
    for (std::size_t j = 0; j < right.normals.size(); ++j)
      if ((right.normals[j] - mirrored).norm() < 1e-9) {
        EXPECT_NEAR(right.offsets[j], left.offsets[i], 3 * options.resolution) << "face " << i;
      }
  }
}

TEST(ReachableSet, ABandNoLegReachesIsNamed) {
  const Biped biped;
  try {
    (void)reachable_polygon(biped, Side::Left, 1.0, 1.1, herdt2010_com_offset());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no CoM position of the band [1.000, 1.100] m is reachable by the left leg"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace stride::robot
