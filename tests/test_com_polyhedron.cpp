// The CoM polyhedra of §3.2–3.3 in the walking MPC (issue 16): the three schemes of §3.4 on one
// fast walk with a varying CoM height — every sample of the polyhedral schemes is realisable on
// the biped, chapter 2's scheme is not, toes walk faster — the rows (3.8)–(3.9) hold on the walk
// at the samples they constrain, and bad reachability input is named.
#include <gtest/gtest.h>

#include <fstream>

#include <stride/robot/reachable_set.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {
namespace {

// 0.6 m/s forward for 10 s with the CoM around 0.80 m (redirection speed 0.05 m/s): beyond what
// chapter 2's landing polygon (0.28 m steps) and the legs at this height allow.
Scenario fast_walk(FeasibilityScheme scheme) {
  Scenario s = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml");
  s.duration = 10.0;
  s.robot.com_height = 0.80;
  s.vertical.enabled = true;
  s.vertical.redirection_speed = 0.05;
  s.reachability.constraints = scheme;
  s.references = {ReferenceSegment{}, ReferenceSegment{0.8, 0.6, 0.0, 0.0}};
  s.pushes.clear();
  return s;
}

double mean_forward_velocity(const WalkResult& r) { return r.metrics.segments.back().mean_velocity.x(); }

TEST(ComPolyhedron, PolyhedralSchemesWalkRealisablyWhereChapter2DoesNot) {
  const WalkResult polygon = simulate_walk(fast_walk(FeasibilityScheme::FootPolygon));
  const WalkResult polyhedron = simulate_walk(fast_walk(FeasibilityScheme::ComPolyhedron));
  const WalkResult toes = simulate_walk(fast_walk(FeasibilityScheme::ComPolyhedronToes));
  EXPECT_GT(polygon.metrics.unrealisable_samples, 0) << "chapter 2 ignores the legs' reach";
  EXPECT_EQ(polyhedron.metrics.unrealisable_samples, 0) << polyhedron.metrics.first_unrealisable_reason;
  EXPECT_EQ(toes.metrics.unrealisable_samples, 0) << toes.metrics.first_unrealisable_reason;
  for (const WalkResult* r : {&polyhedron, &toes}) {
    EXPECT_FALSE(r->metrics.fell);
    EXPECT_EQ(r->metrics.infeasible_samples, 0);
    EXPECT_GE(r->metrics.min_cop_margin, 0.03 - 1e-9) << "the CoP keeps its margin";
  }
  // The reference is not reachable at this height: the polyhedral schemes slow down (figure 3.5's
  // plateau), toes less so (claim 8).
  EXPECT_LT(mean_forward_velocity(polyhedron), 0.55);
  EXPECT_GT(mean_forward_velocity(toes), mean_forward_velocity(polyhedron) + 0.01);
  // The toe turns: the rear foot's CoP passes its toe joint before lift-off (3.12).
  double largest_toe = 0.0;
  for (const WalkSample& s : toes.samples) largest_toe = std::max({largest_toe, s.left.toe_angle, s.right.toe_angle});
  EXPECT_GT(largest_toe, 0.3);
  std::cout << "[ info     ] mean forward velocity at 0.6 m/s: foot polygon " << mean_forward_velocity(polygon)
            << " m/s (" << polygon.metrics.unrealisable_samples << " unrealisable samples"
            << (polygon.metrics.fell ? ", fell" : "") << "), polyhedron " << mean_forward_velocity(polyhedron)
            << ", with toes " << mean_forward_velocity(toes) << "; largest toe angle " << largest_toe << " rad\n";
}

TEST(ComPolyhedron, TheCoMIsWithinReachOfBothFeetAroundEveryDoubleSupport) {
  // (3.9) at touchdown and one sample before, (3.8) at lift-off and one sample after, checked on
  // the walk itself (the plant follows the plan exactly, so the walk meets what the QP imposed)
  // against the polygons of the band of each sample's height.
  const Scenario s = fast_walk(FeasibilityScheme::ComPolyhedron);
  const WalkResult r = simulate_walk(s);
  const robot::ReachableSet set = robot::load_reachable_set(robot::default_reachable_set());
  const auto in_reach = [&](const WalkSample& at, const FootState& foot, Support side) {
    const robot::ReachableBand* band = set.band_at(at.com_height);
    EXPECT_NE(band, nullptr) << at.t;
    if (!band) return;
    robot::ReachablePolygon polygon = band->polygon(side == Support::Left ? robot::Side::Left : robot::Side::Right, false);
    for (double& b : polygon.offsets) b += 2e-3;  // the cubic's dropped jerk term (models/lipm_walking.hpp)
    const Eigen::Vector2d d = rotate(-foot.yaw, Eigen::Vector2d(at.com(0), at.com(3)) - foot.position.head<2>());
    EXPECT_TRUE(polygon.contains(d)) << "t = " << at.t << ": CoM at " << d.transpose() << " from the " << to_string(side) << " foot";
  };
  int checked = 0;
  for (std::size_t i = 2; i + 2 < r.samples.size(); ++i) {
    const WalkSample& lift = r.samples[i];
    const WalkSample& before = r.samples[i - 1];
    if (before.support == Support::Double || lift.support == before.support) continue;
    // lift.support took over at this sample: the touchdown was the previous sample.
    const Support landed = lift.support, rear = before.support;
    const FootState& landed_foot = landed == Support::Left ? lift.left : lift.right;
    const FootState& rear_foot = rear == Support::Left ? before.left : before.right;
    in_reach(before, landed_foot, landed);
    in_reach(r.samples[i - 2], landed_foot, landed);
    in_reach(lift, rear_foot, rear);
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(ComPolyhedron, BadReachabilityInputIsNamed) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const auto load_error = [&](const std::string& text) -> std::string {
    const std::filesystem::path file = dir / "stride_bad_reachability.yaml";
    std::ofstream(file) << text;
    try {
      (void)load_scenario(file);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string unknown = load_error("reachability: {constraints: polyhedron}\n");
  EXPECT_NE(unknown.find("reachability.constraints"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("com_polyhedron_toes"), std::string::npos) << unknown;
  const std::string key = load_error("reachability: {polyhedra: yes}\n");
  EXPECT_NE(key.find("reachability.polyhedra"), std::string::npos) << key;

  Scenario missing = fast_walk(FeasibilityScheme::ComPolyhedron);
  missing.reachability.reachable_set = dir / "no_such_reachable_set.txt";
  try {
    (void)simulate_walk(missing);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_reachable_set.txt"), std::string::npos) << e.what();
  }
  Scenario too_high = fast_walk(FeasibilityScheme::ComPolyhedron);
  too_high.robot.com_height = 0.90;
  try {
    (void)simulate_walk(too_high);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("outside the heights the biped's legs reach"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stride::walking
