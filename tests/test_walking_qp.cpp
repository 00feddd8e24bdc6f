// The generic path (models/lipm_walking.hpp → multiple shooting → condensing with the fixed step
// displacements eliminated) gives exactly the thesis' closed-form QP of appendix A:
// (2.44)–(2.46) prediction matrices, (2.54)–(2.56) objective, (2.61) CoP and (2.62) foot
// placement constraints — in the thesis' variables u = (C̈^x, P̄^x, C̈^y, P̄^y) of (2.53),
// u = M z + o, with z the condensed QP's variables.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <stride/walking/walking_mpc.hpp>

namespace stride::walking {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// (2.44)–(2.46) with the corrections of DESIGN.md ("Known slips"): rows i = 1..N, jerks j = 1..N.
struct ClosedForm {
  MatrixXd Sp, Up, Sv, Uv, Sz, Uz;
  ClosedForm(int N, double T, double h_over_g) {
    Sp.resize(N, 3), Sv.resize(N, 3), Sz.resize(N, 3);
    Up.setZero(N, N), Uv.setZero(N, N), Uz.setZero(N, N);
    for (int i = 1; i <= N; ++i) {
      Sp.row(i - 1) << 1, i * T, i * i * T * T / 2;
      Sv.row(i - 1) << 0, 1, i * T;
      Sz.row(i - 1) << 1, i * T, i * i * T * T / 2 - h_over_g;
      for (int j = 1; j <= i; ++j) {
        const int d = i - j;
        Up(i - 1, j - 1) = (1 + 3 * d + 3 * d * d) * T * T * T / 6;
        Uv(i - 1, j - 1) = (1 + 2 * d) * T * T / 2;
        Uz(i - 1, j - 1) = Up(i - 1, j - 1) - T * h_over_g;
      }
    }
  }
};

TEST(WalkingQp, GenericPathEqualsTheClosedFormQpOfAppendixA) {
  Scenario scenario;
  scenario.weights.jerk = 1e-3;  // α, β away from the defaults so that a mix-up shows
  scenario.weights.cop_centring = 0.2;
  const int N = scenario.horizon.samples, P = 8;
  const double T = scenario.horizon.sample_time;
  const Robot& robot = scenario.robot;
  const double hg = robot.com_height / robot.gravity, alpha = scenario.weights.jerk,
               beta = scenario.weights.cop_centring;
  const ClosedForm cf(N, T, hg);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);

  for (int j = 1; j < P - 1; ++j) {  // every sample of a support with the swing foot in the air
    GaitSchedule gait(P, Support::Left, 1);
    gait.advance(false);
    for (int i = 0; i < j; ++i) gait.advance(false);
    ASSERT_EQ(gait.current_support(), Support::Left);
    ASSERT_EQ(gait.sample_in_support(), j);

    MpcMeasurement in;
    for (int i = 0; i < 6; ++i) in.com(i) = 0.1 * u(rng);
    in.left.position = {0.3 + 0.05 * u(rng), 0.1 + 0.02 * u(rng)};
    in.right.position = {0.1, -0.1};
    in.foot_in_air = {0.2 + 0.05 * u(rng), -0.1};
    in.velocity_reference = {0.3 * u(rng), 0.1 * u(rng)};
    WalkingMpc mpc(scenario);
    mpc.step(gait, in);
    const solvers::qp::QpProblem& qp = mpc.condenser().qp();

    // The schedule: sample i (1..N) on the current foot (V) or on previewed foot s (V̄).
    const int first = P - 1 - j;  // stage of the first landing: samples first+1.. are foot 1
    const int m = 2;
    ASSERT_EQ(qp.n(), 2 * N + 2 * m) << "j = " << j;
    VectorXd V = VectorXd::Zero(N);
    MatrixXd Vbar = MatrixXd::Zero(N, m);
    for (int i = 1; i <= N; ++i) {
      const int stage = i - 1;
      if (stage < first)
        V(i - 1) = 1;
      else if (stage < first + P)
        Vbar(i - 1, 0) = 1;
      else
        Vbar(i - 1, 1) = 1;
    }
    // u = M z + o: z is (jerk^x_k, jerk^y_k [, Δf^x_k, Δf^y_k at the two landings]) per stage.
    const int nu_th = 2 * (N + m);
    MatrixXd M = MatrixXd::Zero(nu_th, qp.n());
    VectorXd o = VectorXd::Zero(nu_th);
    int col = 0;
    int landing = 0;
    for (int k = 0; k < N; ++k) {
      M(k, col) = 1;              // C̈^x_k
      M(N + m + k, col + 1) = 1;  // C̈^y_k
      col += 2;
      if (k == first || k == first + P) {  // P̄_s = f_0 + Σ_{s' ≤ s} Δf_{s'}
        for (int s = landing; s < m; ++s) {
          M(N + s, col) = 1;
          M(2 * N + m + s, col + 1) = 1;
        }
        col += 2;
        ++landing;
      }
    }
    ASSERT_EQ(col, qp.n());
    for (int s = 0; s < m; ++s) {
      o(N + s) = in.left.position.x();
      o(2 * N + m + s) = in.left.position.y();
    }

    // (2.54)–(2.56) with γ = 0.
    MatrixXd Qp(N + m, N + m);
    Qp << cf.Uv.transpose() * cf.Uv + alpha * MatrixXd::Identity(N, N) +
              beta * cf.Uz.transpose() * cf.Uz,
        -beta * cf.Uz.transpose() * Vbar, -beta * Vbar.transpose() * cf.Uz,
        beta * Vbar.transpose() * Vbar;
    MatrixXd Q = MatrixXd::Zero(nu_th, nu_th);
    Q.topLeftCorner(N + m, N + m) = Qp;
    Q.bottomRightCorner(N + m, N + m) = Qp;
    VectorXd r(nu_th);
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector3d c_hat = in.com.segment<3>(3 * axis);
      const double p_hat = in.left.position(axis);
      const VectorXd ref = VectorXd::Constant(N, in.velocity_reference(axis));
      const VectorXd z_free = cf.Sz * c_hat - V * p_hat;
      r.segment(axis * (N + m), N) =
          cf.Uv.transpose() * (cf.Sv * c_hat - ref) + beta * cf.Uz.transpose() * z_free;
      r.segment(axis * (N + m) + N, m) = -beta * Vbar.transpose() * z_free;
    }
    const MatrixXd H_thesis = M.transpose() * Q * M;
    const VectorXd g_thesis = M.transpose() * (Q * o + r);
    EXPECT_LE((qp.H - H_thesis).lpNorm<Eigen::Infinity>(),
              1e-12 * H_thesis.lpNorm<Eigen::Infinity>())
        << "j = " << j;
    EXPECT_LE((qp.g - g_thesis).lpNorm<Eigen::Infinity>(),
              1e-12 * (1 + g_thesis.lpNorm<Eigen::Infinity>()))
        << "j = " << j;

    // (2.61), yaw 0: per sample i and axis, Z_i − (V p̂ + V̄ P̄)_i within the shrunk sole.
    const double half[2] = {0.5 * robot.sole_length - robot.cop_margin,
                            0.5 * robot.sole_width - robot.cop_margin};
    // (2.62): n_jᵀ(P̄_1 − p̂) ≤ h_j for the right foot landing (relative to the left support),
    // n_jᵀ(P̄_2 − P̄_1) mirrored for the left foot.
    const models::LipmWalking& model = mpc.model();
    int row = 0;
    for (int k = 0; k < N; ++k) {
      for (int axis = 0; axis < 2; ++axis, ++row) {
        VectorXd a_th = VectorXd::Zero(nu_th);  // the row over u
        a_th.segment(axis * (N + m), N) = cf.Uz.row(k).transpose();
        a_th.segment(axis * (N + m) + N, m) = -Vbar.row(k).transpose();
        const double offset =
            cf.Sz.row(k).dot(in.com.segment<3>(3 * axis)) - V(k) * in.left.position(axis);
        const VectorXd a = M.transpose() * a_th;
        const double shift = offset + a_th.dot(o);
        EXPECT_LE((qp.A.row(row).transpose() - a).lpNorm<Eigen::Infinity>(), 1e-12)
            << "j " << j << " stage " << k;
        EXPECT_NEAR(qp.lbA(row), -half[axis] - shift, 1e-12) << "j " << j << " stage " << k;
        EXPECT_NEAR(qp.ubA(row), half[axis] - shift, 1e-12) << "j " << j << " stage " << k;
      }
      if (k == first || k == first + P) {
        const int s = k == first ? 0 : 1;
        const double side = s == 0 ? 1.0 : -1.0;  // right foot first, then the left one, mirrored
        for (int e = 0; e < model.polygon_edges; ++e, ++row) {
          VectorXd a_th = VectorXd::Zero(nu_th);
          const auto& n = model.polygon_normals[static_cast<std::size_t>(e)];
          a_th(N + s) = n[0];
          a_th(2 * N + m + s) = side * n[1];
          double shift = 0.0;
          if (s == 1) {
            a_th(N) = -n[0];
            a_th(2 * N + m) = -side * n[1];
          } else {
            shift = -(n[0] * in.left.position.x() + n[1] * in.left.position.y());
          }
          const VectorXd a = M.transpose() * a_th;
          shift += a_th.dot(o);
          EXPECT_LE((qp.A.row(row).transpose() - a).lpNorm<Eigen::Infinity>(), 1e-12)
              << "j " << j << " edge " << e;
          EXPECT_NEAR(qp.ubA(row), model.polygon_offsets[static_cast<std::size_t>(e)] - shift,
                      1e-12);
          EXPECT_EQ(qp.lbA(row), -std::numeric_limits<double>::infinity());
        }
      }
    }
    EXPECT_EQ(row, qp.m());
    // (2.25): the first landing within (t_d − t) v_max of the foot in the air, per axis.
    const double radius = first * T * robot.max_foot_speed;
    const int c1 = 2 * (first + 1);  // its Δf^x column
    for (int axis = 0; axis < 2; ++axis) {
      const double centre = in.foot_in_air(axis) - in.left.position(axis);
      EXPECT_NEAR(qp.lb(c1 + axis), centre - radius, 1e-12);
      EXPECT_NEAR(qp.ub(c1 + axis), centre + radius, 1e-12);
    }
  }
}

}  // namespace
}  // namespace stride::walking
