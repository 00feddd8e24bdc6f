// §3.1 on the generic path (issue 16): the cart-table relation (3.1), z = c − c^z/(c̈^z + g) c̈,
// with a predefined CoM height per stage makes the walking MPC linear time-varying and keeps it a
// QP. A constant height through the LTV model gives chapter 2's QP and plan bit for bit; a
// varying one predicts what a step-by-step simulation of its plan does.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <stride/walking/gait_schedule.hpp>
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

}  // namespace
}  // namespace stride::walking
