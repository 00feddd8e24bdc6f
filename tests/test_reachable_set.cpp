// The conservative reachable-set polygons (3.4) of §3.2 on the MuJoCo biped (issue 16): points
// sampled inside a band's polygon are reachable by the leg's IK at every height of the band, flat
// and on the toe (§3.3), also on the secant between the two; the stored set is what the model
// gives; malformed set files are named by line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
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

TEST(ReachableSet, TheStoredSetIsWhatTheModelGives) {
  // data/biped/hrp2_like_reachable.txt against a recomputation of two of its bands: regenerate it
  // with `stride biped reachable-set` when the model changes.
  const ReachableSet stored = load_reachable_set(default_reachable_set());
  ASSERT_GE(stored.bands.size(), 10u);
  EXPECT_EQ(stored.model, "hrp2_like.xml");
  EXPECT_NEAR(stored.com_offset.x(), herdt2010_com_offset().x(), 1e-12) << "the offset of herdt2010's stance";
  EXPECT_NEAR(stored.com_offset.z(), herdt2010_com_offset().z(), 1e-12);
  EXPECT_NEAR(stored.toe_angle, std::numbers::pi / 4, 1e-15) << "§3.3: 45°";
  const Biped biped;
  for (std::size_t b : {std::size_t{0}, stored.bands.size() - 1}) {
    const ReachableBand& band = stored.bands[b];
    for (Side side : {Side::Left, Side::Right})
      for (bool toe : {false, true}) {
        const ReachablePolygon again = reachable_polygon(biped, side, band.low, band.high, stored.com_offset,
                                                         stored.options, toe ? stored.toe_angle : 0.0);
        const ReachablePolygon& kept = band.polygon(side, toe);
        ASSERT_EQ(again.offsets.size(), kept.offsets.size());
        for (std::size_t j = 0; j < kept.offsets.size(); ++j)
          EXPECT_NEAR(kept.offsets[j], again.offsets[j], 1e-12) << band.low << " " << to_string(side) << " toe " << toe;
      }
  }
  // The band above the stored ones is out of reach, flat or on the toe: the set ends where the legs do.
  int out_of_reach = 0;
  for (double toe : {0.0, stored.toe_angle}) {
    try {
      (void)reachable_polygon(biped, Side::Left, stored.highest(), stored.highest() + 0.01, stored.com_offset,
                              stored.options, toe);
    } catch (const std::runtime_error&) {
      ++out_of_reach;
    }
  }
  EXPECT_GE(out_of_reach, 1);
}

TEST(ReachableSet, OnTheToeTheCoMReachesFartherAheadAndTheSecantIsConservative) {
  // §3.3, figure 3.2: turned 45° about its toe, the rear foot lets the CoM go farther ahead. The
  // secant (3.13)/(3.17) interpolates each face's offset between the flat polygon (s = 0) and the
  // one on the toe (s = 1). Checked by IK: points inside the interpolated polygon at s are
  // reachable with the toe at s · 45° (passive-like), or at some angle of the toe's range (active
  // toes, §3.3: "active toes can compensate for intermediate violations"), over the ankle rolls
  // the sampled points need (the thesis states [−25°, 25°] for HRP-2).
  const ReachableSet set = load_reachable_set(default_reachable_set());
  const Biped biped;
  const ReachableBand& band = *set.band_at(0.805);
  const ReachablePolygon& flat = band.polygon(Side::Left, false);
  const ReachablePolygon& toe = band.polygon(Side::Left, true);
  EXPECT_GT(toe.offsets[0], flat.offsets[0] + 0.05) << "at least 5 cm farther ahead";
  std::cout << "[ info     ] CoM in [" << band.low << ", " << band.high << "] m: up to " << flat.offsets[0]
            << " m ahead of the flat foot, " << toe.offsets[0] << " m on the toe\n";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5), z(band.low, band.high);
  const LegGeometry& leg = biped.leg(Side::Left);
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    ReachablePolygon secant = flat;
    for (std::size_t j = 0; j < secant.offsets.size(); ++j)
      secant.offsets[j] += s * (toe.offsets[j] - flat.offsets[j]) - set.options.resolution;
    int inside = 0, at_secant_angle = 0, active = 0;
    double roll_low = 0.0, roll_high = 0.0;
    for (int trial = 0; trial < 20000 && inside < 600; ++trial) {
      const Eigen::Vector2d d(u(rng), u(rng));
      if (!secant.contains(d)) continue;
      ++inside;
      const double height = z(rng);
      Pose waist;
      waist.position = Eigen::Vector3d(d.x(), d.y(), height) - set.com_offset;
      const LegIk ik = biped.leg_ik(Side::Left, waist, foot_ankle_pose(leg, Eigen::Vector3d::Zero(), 0.0, s * set.toe_angle));
      if (ik.status == IkStatus::Solved) {
        ++at_secant_angle;
        roll_low = std::min(roll_low, ik.q(5));
        roll_high = std::max(roll_high, ik.q(5));
        continue;
      }
      for (double angle = leg.toe_limits.first; angle <= leg.toe_limits.second + 1e-12; angle += std::numbers::pi / 36)
        if (leg_reaches(biped, Side::Left, d, height, set.com_offset, angle)) {
          ++active;
          break;
        }
    }
    ASSERT_GE(inside, 300);
    EXPECT_EQ(at_secant_angle + active, inside) << "s = " << s << ": points no toe angle makes reachable";
    if (s == 0.0 || s == 1.0) {
      EXPECT_EQ(at_secant_angle, inside) << "the ends are the polygons themselves";
    }
    std::cout << "[ info     ] s = " << s << ": " << at_secant_angle << " of " << inside
              << " points reachable at the toe angle s * 45 deg, " << active << " at another; ankle roll "
              << roll_low * 180 / std::numbers::pi << " to " << roll_high * 180 / std::numbers::pi << " deg\n";
  }
}

TEST(ReachableSet, MalformedFilesAreNamedByLine) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "stride_bad_reachable.txt";
  const auto expect_error = [&](const std::string& text, const std::string& message) {
    std::ofstream(file) << text;
    try {
      (void)load_reachable_set(file);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  expect_error("faces 3\nband 0.8 0.81 left flat 1 2\n", ":2: band: expected 3 offsets");
  expect_error("faces 3\nband 0.8 0.81 middle flat 1 2 3\n", ":2: band: the side must be left or right");
  expect_error("faces 3\nbogus 1\n", ":2: unknown key 'bogus'");
  expect_error("band 0.8 0.81 left flat 1 2 3\n", ":1: band before faces");
  expect_error("faces 3\nband 0.8 0.81 left flat 1 2 3\n", "lacks a polygon");
  expect_error("faces 3\n", "no band");
  EXPECT_THROW((void)load_reachable_set(file.string() + ".missing"), std::runtime_error);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace stride::robot
