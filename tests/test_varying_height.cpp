// §3.1 on the generic path (issue 16): the cart-table relation (3.1), z = c − c^z/(c̈^z + g) c̈,
// with a predefined CoM height per stage makes the walking MPC linear time-varying and keeps it a
// QP. A constant height through the LTV model gives chapter 2's QP and plan bit for bit; a
// varying one predicts what a step-by-step simulation of its plan does.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <fstream>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/gait_schedule.hpp>
#include <stride/walking/scenario_error.hpp>
#include <stride/walking/vertical_motion.hpp>
#include <stride/walking/walking_mpc.hpp>

namespace stride::walking {
namespace {

using Eigen::VectorXd;

bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// A support of P = 8 samples on the left foot, `j` samples in, the right foot in the air, and a
// random CoM state and reference (as test_walking_qp.cpp's closed-form check).
struct WalkingSample {
  Scenario scenario;
  GaitSchedule gait{8, Support::Left, 1};
  MpcMeasurement in;
};

WalkingSample walking_sample(int j, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  WalkingSample s;
  s.gait.advance(false);
  for (int i = 0; i < j; ++i) s.gait.advance(false);
  for (int i = 0; i < 6; ++i) s.in.com(i) = 0.1 * u(rng);
  s.in.left.position = {0.3 + 0.05 * u(rng), 0.1 + 0.02 * u(rng)};
  s.in.right.position = {0.1, -0.1};
  s.in.foot_in_air = {0.2 + 0.05 * u(rng), -0.1};
  s.in.velocity_reference = {0.3 * u(rng), 0.1 * u(rng)};
  return s;
}

TEST(VaryingHeight, AConstantHeightReproducesChapter2BitForBit) {
  std::mt19937 rng(21);
  for (int j = 0; j < 7; ++j) {
    WalkingSample s = walking_sample(j, rng);
    const int N = s.scenario.horizon.samples;
    WalkingMpc lti(s.scenario), ltv(s.scenario, true);
    MpcMeasurement constant = s.in;
    constant.com_height = VectorXd::Constant(N, s.scenario.robot.com_height);
    constant.com_height_acceleration = VectorXd::Zero(N);
    const MpcSolution a = lti.step(s.gait, s.in), b = ltv.step(s.gait, constant);
    const solvers::qp::QpProblem &qa = lti.condenser().qp(), &qb = ltv.condenser().qp();
    EXPECT_TRUE(bitwise_equal(qa.H, qb.H)) << "j = " << j;
    EXPECT_TRUE(bitwise_equal(qa.g, qb.g)) << "j = " << j;
    EXPECT_TRUE(bitwise_equal(qa.A, qb.A)) << "j = " << j;
    EXPECT_TRUE(bitwise_equal(qa.lbA, qb.lbA)) << "j = " << j;
    EXPECT_TRUE(bitwise_equal(qa.ubA, qb.ubA)) << "j = " << j;
    EXPECT_TRUE(bitwise_equal(lti.plan(), ltv.plan())) << "j = " << j;
    EXPECT_TRUE(bitwise_equal(a.jerk, b.jerk) && bitwise_equal(a.landing, b.landing)) << "j = " << j;
  }
}

TEST(VaryingHeight, TheLtvPredictionIsWhatItsPlanDoesStepByStep) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int j = 0; j < 7; ++j) {
    WalkingSample s = walking_sample(j, rng);
    const Robot& robot = s.scenario.robot;
    const int N = s.scenario.horizon.samples;
    const double T = s.scenario.horizon.sample_time;
    WalkingMpc ltv(s.scenario, true);
    s.in.com_height.resize(N);
    s.in.com_height_acceleration.resize(N);
    for (int k = 0; k < N; ++k) {
      s.in.com_height(k) = 0.80 + 0.05 * u(rng);            // c^z at k + 1 [m]
      s.in.com_height_acceleration(k) = 1.5 * u(rng);       // c̈^z at k + 1 [m/s²]
    }
    const MpcSolution& solution = ltv.step(s.gait, s.in);
    ASSERT_FALSE(solution.infeasible) << "j = " << j;
    const VectorXd& w = ltv.plan();
    constexpr int nx = models::LipmWalking::nx, nz = nx + models::LipmWalking::nu;
    // The plan's jerks applied to the exact LIPM from the measured state, sample by sample.
    Eigen::Matrix<double, 6, 1> c = s.in.com;
    double differs = 0.0;
    for (int k = 0; k < N; ++k) {
      for (int axis = 0; axis < 2; ++axis) {
        double* a = c.data() + 3 * axis;
        const double jerk = w(k * nz + nx + axis);
        a[0] += T * a[1] + T * T / 2 * a[2] + T * T * T / 6 * jerk;
        a[1] += T * a[2] + T * T / 2 * jerk;
        a[2] += T * jerk;
      }
      const auto next = w.segment<nx>((k + 1) * nz);
      for (int i = 0; i < 6; ++i)
        ASSERT_NEAR(next(i), c(i), 1e-9 * (1 + std::abs(c(i)))) << "j " << j << " stage " << k << " state " << i;
      // (3.1) at k + 1 with the stage's height: inside the shrunk sole of the support (yaw 0).
      const double ratio = s.in.com_height(k) / (robot.gravity + s.in.com_height_acceleration(k));
      const Eigen::Vector2d cop(c(0) - ratio * c(2), c(3) - ratio * c(5));
      const Eigen::Vector2d relative = cop - next.segment<2>(6);
      // The model's own CoP rows (2.57) at the stage's parameters say the same (yaw 0).
      const double p[models::LipmWalking::np] = {s.in.velocity_reference.x(), s.in.velocity_reference.y(), 1, 0, 1, 0,
                                                 s.in.com_height(k), s.in.com_height_acceleration(k)};
      double h[models::LipmWalking::nh];
      ltv.model().path_constraints(w.data() + k * nz, w.data() + k * nz + nx, p, h);
      EXPECT_NEAR(h[0], relative.x(), 1e-9) << "j " << j << " stage " << k;
      EXPECT_NEAR(h[1], relative.y(), 1e-9) << "j " << j << " stage " << k;
      EXPECT_LE(std::abs(relative.x()), 0.5 * robot.sole_length - robot.cop_margin + 1e-9) << "j " << j << " stage " << k;
      EXPECT_LE(std::abs(relative.y()), 0.5 * robot.sole_width - robot.cop_margin + 1e-9) << "j " << j << " stage " << k;
      const double constant = robot.com_height / robot.gravity;
      differs = std::max(differs, (Eigen::Vector2d(c(0) - constant * c(2), c(3) - constant * c(5)) - cop).norm());
    }
    EXPECT_GT(differs, 1e-4) << "the heights must matter for this test to mean anything";
  }
}

Scenario herdt2010() { return load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/herdt2010.yaml"); }

// (3.22) on the sample grid: each support's quintic starts and ends at H with ±V and no
// acceleration (at rest into the first step and out of the last), symmetric in between.
TEST(VaryingHeight, TheHeightFollowsTheRedirectionQuintics) {
  VerticalMotion vertical{true, 0.05};
  const double H = 0.814, T = 0.1, V = vertical.redirection_speed;
  constexpr int P = 8;
  GaitSchedule gait(P, Support::Left, 1);
  EXPECT_EQ(com_height_at(gait, vertical, H, T).velocity, 0.0) << "standing";
  gait.advance(false);
  ASSERT_TRUE(gait.first_support());
  for (int support = 0; support < 4; ++support) {
    const bool first = support == 0, last = support == 3;
    std::vector<HeightState> z;
    for (int s = 0; s < P; ++s) {
      ASSERT_EQ(gait.sample_in_support(), s);
      ASSERT_EQ(gait.last_support(), last) << "support " << support;
      z.push_back(com_height_at(gait, vertical, H, T));
      gait.advance(support >= 2);  // stop from the third support on: the fourth is the last
    }
    EXPECT_NEAR(z.front().position, H, 1e-12);
    EXPECT_NEAR(z.back().position, H, 1e-12);
    EXPECT_NEAR(z.front().velocity, first ? 0.0 : V, 1e-12) << "support " << support;
    EXPECT_NEAR(z.back().velocity, last ? 0.0 : -V, 1e-12) << "support " << support;
    EXPECT_NEAR(z.front().acceleration, 0.0, 1e-10);
    EXPECT_NEAR(z.back().acceleration, 0.0, 1e-10);
    if (!first && !last) {
      for (int s = 0; s < P; ++s) EXPECT_NEAR(z[s].position, z[P - 1 - s].position, 1e-12) << "symmetric";
      EXPECT_GT(z[P / 2].position, H + 0.25 * V * (P - 1) * T) << "the CoM rises over the single support";
    }
  }
  EXPECT_TRUE(gait.standing());
  EXPECT_EQ(com_height_at(gait, vertical, H, T).position, H);
}

TEST(VaryingHeight, AConstantHeightClosedLoopIsChapter2BitForBit) {
  const Scenario lti = herdt2010();
  Scenario ltv = lti;
  ltv.vertical = {true, 0.0};  // the LTV path with c^z ≡ h
  const WalkResult a = simulate_walk(lti), b = simulate_walk(ltv);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_TRUE(bitwise_equal(a.samples[i].com, b.samples[i].com)) << "t = " << a.samples[i].t;
    ASSERT_TRUE(bitwise_equal(a.samples[i].cop, b.samples[i].cop)) << "t = " << a.samples[i].t;
  }
  ASSERT_EQ(a.footprints.size(), b.footprints.size());
  for (std::size_t i = 0; i < a.footprints.size(); ++i)
    EXPECT_TRUE(bitwise_equal(a.footprints[i].position, b.footprints[i].position));
}

// herdt2010 with a vertical oscillation: the LTV MPC keeps the CoP of (3.1) — with the
// oscillating height — inside the soles' margin in closed loop, and tracks the references.
TEST(VaryingHeight, Herdt2010WithAVerticalOscillationKeepsItsCoPMargin) {
  Scenario s = herdt2010();
  s.vertical = {true, 0.05};
  const WalkResult r = simulate_walk(s);
  EXPECT_TRUE(r.metrics.survived());
  EXPECT_GE(r.metrics.min_cop_margin, s.robot.cop_margin - 1e-9);
  double highest = 0.0, cop_shift = 0.0;
  for (const WalkSample& w : r.samples) {
    highest = std::max(highest, w.com_height);
    const double constant = s.robot.com_height / s.robot.gravity;
    cop_shift = std::max(cop_shift, (Eigen::Vector2d(w.com(0) - constant * w.com(2), w.com(3) - constant * w.com(5)) - w.cop).norm());
  }
  EXPECT_GT(highest, s.robot.com_height + 0.005);
  EXPECT_GT(cop_shift, 1e-3) << "the height must move the CoP for this test to mean anything";
  for (const SegmentMetrics& seg : r.metrics.segments)
    if (seg.samples > 0 && seg.reference.x() > 0) {
      EXPECT_LT(seg.error, 0.02) << "from " << seg.start << " s";
    }
  std::cout << "[ info     ] herdt2010 with |dc^z(t_r)| = 0.05 m/s: CoM up to " << highest << " m, CoP moved up to "
            << cop_shift << " m by the height, " << r.metrics.unrealisable_samples << " samples not realisable\n";
}

TEST(VaryingHeight, ABadVerticalSectionIsNamed) {
  const std::string path = testing::TempDir() + "vertical_bad.yaml";
  const auto error_of = [&](const char* text) {
    std::ofstream(path) << text;
    try {
      (void)load_scenario(path);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string negative = error_of("vertical:\n  redirection_speed: -0.1\n");
  EXPECT_NE(negative.find("vertical.redirection_speed"), std::string::npos) << negative;
  const std::string unknown = error_of("vertical:\n  redirection_height: 0.9\n");
  EXPECT_NE(unknown.find("redirection_height"), std::string::npos) << unknown;
}

}  // namespace
}  // namespace stride::walking
