// Appendix C's three-point-mass linear MPC (§3.6.4, (3.39)–(3.50)) on the generic QP path:
// its CoP rows are the three masses' CoP (3.34) of the plan they encode, with the swing leg on
// the quintic the closed loop flies (checked against an independent simulation for any QP
// point, not only the optimum); zero leg masses give back the one-mass MPC; and in closed loop
// the CoP the MPC keeps inside the soles is the one the multibody biped realises better.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <stride/solvers/bitwise_equal.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/scenario_error.hpp>
#include <stride/walking/swing_foot.hpp>
#include <stride/walking/three_mass_cop.hpp>
#include <stride/walking/walking_mpc.hpp>

namespace stride::walking {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// A dense-QP row's value at the QP point z: A z plus the constant the linearisation and the
// condensing moved into its bounds (the constraint's lower bound minus the dense one).
double row_value(const solvers::qp::QpProblem& qp, int row, const VectorXd& z, double lower) {
  return qp.A.row(row).dot(z) + lower - qp.lbA(row);
}

// For every sample of a support with the foot in the air, any point of the condensed QP: its
// CoP rows (2.57) equal (3.34) of the particles simulated from the plan that point expands to —
// the waist from the plan's states, the stance leg at rest above its foot, the swing leg on
// SwingFootTrajectory replanned from its measured state to the plan's landing (as the closed
// loop flies it), later swings from rest to rest between the plan's supports. With toes, the
// lift-off rows (3.17) read the same CoP one sample earlier; their bounds are those of the
// one-mass MPC (the masses do not move them), whose rows are linear without a constant.
void check_cop_rows(FeasibilityScheme scheme) {
  Scenario scenario;
  scenario.reachability.constraints = scheme;
  scenario.three_mass = {true, 40.0, 9.0, 0.35};  // heavy legs: their share is large here
  Scenario one_mass = scenario;
  one_mass.three_mass.enabled = false;
  const int N = scenario.horizon.samples, P = 8;
  const double T = scenario.horizon.sample_time, g = scenario.robot.gravity;
  const ThreeMassModel model{40.0, 9.0, 9.0, 0.35};
  using M = models::LipmWalking;
  constexpr int nx = M::nx, nu = M::nu, nz = nx + nu;
  const Robot& robot = scenario.robot;  // the CoP rectangle (2.57) of one sole
  const double half[2] = {0.5 * robot.sole_length - robot.cop_margin, 0.5 * robot.sole_width - robot.cop_margin};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int toe_rows = 0;
  for (int j = 0; j < P - 1; ++j) {
    GaitSchedule gait(P, Support::Left, 1);
    gait.advance(false);
    for (int i = 0; i < j; ++i) gait.advance(false);
    ASSERT_EQ(gait.sample_in_support(), j);
    MpcMeasurement in;
    for (int i = 0; i < 6; ++i) in.com(i) = 0.05 * u(rng);
    in.com(0) += 0.1;
    in.com(1) += 0.4;
    in.left.position = {0.2, 0.1};
    in.right.position = {0.0, -0.1};  // where the swing foot lifted off
    in.velocity_reference = {0.4, 0.0};
    // The swing in the air since −j T towards a first target, measured now.
    SwingFootTrajectory air;
    FootState lifted;
    lifted.position << in.right.position, 0.0;
    air.start(lifted, -j * T, {0.45, -0.08}, 0.0, (P - 1 - j) * T);
    const FootState now = air.at(0.0);
    in.foot_in_air = now.position.head<2>();
    in.foot_in_air_velocity = now.velocity.head<2>();
    in.foot_in_air_acceleration = now.acceleration.head<2>();
    // A varying waist height: the denominators of (3.34) move too.
    in.com_height.resize(N);
    in.com_height_acceleration.resize(N);
    for (int k = 0; k < N; ++k) {
      in.com_height(k) = 0.8 + 0.02 * std::sin(0.7 * (k + 1));
      in.com_height_acceleration(k) = 0.8 * std::cos(0.9 * (k + 1));
    }
    in.com_height_now = 0.8;
    in.com_height_acceleration_now = 0.3;
    WalkingMpc mpc(scenario, true), twin(one_mass, true);
    mpc.step(gait, in);
    twin.step(gait, in);
    const solvers::qp::QpProblem& qp = mpc.condenser().qp();
    const ocp::OcpQp& structured = mpc.structured_qp();

    solvers::qp::QpResult point;
    point.x.resize(qp.n());
    for (int a = 0; a < qp.n(); ++a) point.x(a) = 0.3 * u(rng);
    VectorXd w(mpc.plan().size());  // the QP is at w = 0: the step is the plan, from x_0 measured
    mpc.condenser().expand_primal(point, w);
    const auto state = [&](int k) { return w.segment<nx>(k * nz); };
    const auto step = [&](int k) { return Vector2d(w.segment<2>(k * nz + nx + 2)); };

    // The supports of samples 0..N and the stage that began each (−1: the current one).
    const auto& preview = mpc.preview();
    std::vector<int> began(N + 1, -1), index(N + 1, j);
    for (int k = 0; k < N; ++k) {
      const bool change = preview[static_cast<std::size_t>(k)].transition != Transition::None;
      began[k + 1] = change ? k : began[k];
      index[k + 1] = change ? 0 : index[k] + 1;
    }
    // z − f of the simulated particles at samples 0..N.
    std::vector<Vector2d> cop(N + 1);
    for (int i = 0; i <= N; ++i) {
      const Vector2d f = state(i).segment<2>(6);
      SwingFootTrajectory swing;  // the swing foot's trajectory over its support
      double t_swing;
      int end = i;
      while (end < N && preview[static_cast<std::size_t>(end)].transition == Transition::None) ++end;
      if (began[i] < 0) {
        swing = air;
        ASSERT_LT(end, N);
        swing.replan(0.0, f + step(end), 0.0, (P - 1 - j) * T);
        t_swing = i * T;
      } else {
        const int b = began[i];
        // Beyond the horizon: the step before, mirrored about the support's axis (yaw 0).
        const Vector2d to = end < N ? Vector2d(f + step(end)) : Vector2d(f + Vector2d(step(b).x(), -step(b).y()));
        FootState rest;
        rest.position << f - step(b), 0.0;
        swing.start(rest, 0.0, to, 0.0, (P - 1) * T);
        t_swing = index[i] * T;
      }
      Particles q;
      q.position[0] << state(i)(0), state(i)(3), i == 0 ? in.com_height_now : in.com_height(i - 1);
      q.acceleration[0] << state(i)(2), state(i)(5), i == 0 ? in.com_height_acceleration_now : in.com_height_acceleration(i - 1);
      const FootState s = swing.at(t_swing);
      const bool left_support = (i == 0 ? gait.current_support() : preview[static_cast<std::size_t>(i - 1)].next_support) == Support::Left;
      const int swing_leg = left_support ? 2 : 1;
      q.position[static_cast<std::size_t>(swing_leg)] = s.position + Vector3d(0, 0, model.leg_height);
      q.acceleration[static_cast<std::size_t>(swing_leg)] = s.acceleration;
      q.position[static_cast<std::size_t>(3 - swing_leg)] << f, model.leg_height;
      q.acceleration[static_cast<std::size_t>(3 - swing_leg)].setZero();
      cop[static_cast<std::size_t>(i)] = three_mass_cop(model, q, g) - f;  // yaw 0: the world frame
    }

    int row = 0;
    for (int k = 0; k <= N; ++k) {
      if (k > 0)
        for (int i = 0; i < nx; ++i) row += std::isfinite(structured[k].lbx(i)) || std::isfinite(structured[k].ubx(i));
      if (k == N) break;
      for (int i = 0; i < M::nh; ++i) {
        if (!std::isfinite(structured[k].lg(i)) && !std::isfinite(structured[k].ug(i))) continue;
        if (i < 2) {  // the CoP rows of sample k + 1
          EXPECT_NEAR(row_value(qp, row, point.x, -half[i]), cop[static_cast<std::size_t>(k + 1)](i), 1e-9)
              << "j " << j << " stage " << k << " axis " << i;
        } else if (i >= M::liftoff_row(0) && i < M::liftoff_row(1)) {  // (3.17) at c_{k+1}, z_k
          const int face = i - M::liftoff_row(0);
          const double toe = mpc.stage_parameters()(M::toe_parameter + face, k);
          const auto& n = mpc.model().com_normals[static_cast<std::size_t>(face)];
          const Vector2d c = Vector2d(state(k + 1)(0), state(k + 1)(3)) - state(k).segment<2>(6);
          const double expected = n[0] * c.x() + n[1] * c.y() - toe * cop[static_cast<std::size_t>(k)].x();
          const double bound = twin.structured_qp()[k].ug(i);  // the one mass's rows have no constant
          EXPECT_NEAR(qp.A.row(row).dot(point.x) + bound - qp.ubA(row), expected, 1e-9)
              << "j " << j << " stage " << k << " face " << face;
          toe_rows += toe != 0.0;
        }
        ++row;
      }
    }
  }
  if (scheme == FeasibilityScheme::ComPolyhedronToes) {
    EXPECT_GT(toe_rows, 0) << "the toe rows must be tested";
  }
}

TEST(ThreeMassMpc, TheCoPRowsAreTheThreeMassesOfThePlannedParticles) { check_cop_rows(FeasibilityScheme::FootPolygon); }

TEST(ThreeMassMpc, TheToeRowsReadTheThreeMassesCoPOfTheRearFoot) { check_cop_rows(FeasibilityScheme::ComPolyhedronToes); }

Scenario walk(double speed, bool three_masses, double leg_mass = 2.6) {
  Scenario s = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/walk_com_polyhedron.yaml");
  s.duration = 6.0;
  s.references = {ReferenceSegment{}, ReferenceSegment{0.8, speed, 0.0, 0.0}, ReferenceSegment{4.8}};
  if (three_masses) s.three_mass = {true, 52.8, leg_mass, 0.361};
  return s;
}

TEST(ThreeMassMpc, ZeroLegMassesGiveBackTheOneMassMpc) {
  const WalkResult one = simulate_walk(walk(0.5, false)), three = simulate_walk(walk(0.5, true, 0.0));
  ASSERT_EQ(one.samples.size(), three.samples.size());
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    ASSERT_TRUE(solvers::bitwise_equal(one.samples[i].com, three.samples[i].com)) << "t = " << one.samples[i].t;
    ASSERT_LT((one.samples[i].cop - three.samples[i].cop).norm(), 1e-12) << "t = " << one.samples[i].t;
  }
}

// In closed loop at 0.6 m/s the three-mass MPC keeps its CoP (3.34) inside the shrunk soles,
// and the biped following its plan keeps the true CoP inside its feet where the one-mass plan's
// leaves them (measured: −16.6 mm vs +7.35 mm over 6 s).
TEST(ThreeMassMpc, OnTheBipedTheTrueCoPStaysFartherInsideThanWithOneMass) {
  const Scenario one_mass = walk(0.6, false), three_mass = walk(0.6, true);
  const WalkResult one = simulate_walk(one_mass), three = simulate_walk(three_mass);
  ASSERT_TRUE(one.metrics.survived() && three.metrics.survived());
  EXPECT_GE(three.metrics.min_cop_margin, three_mass.robot.cop_margin - 1e-9);  // of (3.34)
  const TruthSummary a = multibody_truth(one, one_mass).summary, b = multibody_truth(three, three_mass).summary;
  std::cout << "[ info     ] 0.6 m/s: true CoP margin one mass " << 1e3 * a.min_margin << " mm (" << a.unsupported_samples
            << " unsupported), three masses " << 1e3 * b.min_margin << " mm (" << b.unsupported_samples << ")\n";
  EXPECT_GT(b.min_margin, a.min_margin + 0.005);
  EXPECT_LE(b.unsupported_samples, a.unsupported_samples);
}

TEST(ThreeMassMpc, BadThreeMassSectionsAreNamed) {
  const std::string path = testing::TempDir() + "three_mass_bad.yaml";
  const auto error_of = [&](const std::string& text) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    try {
      load_scenario(path);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("three_mass: {leg_mass: -1}\n").find("three_mass.leg_mass"), std::string::npos);
  EXPECT_NE(error_of("three_mass: {waist_mass: 0}\n").find("three_mass.waist_mass"), std::string::npos);
  EXPECT_NE(error_of("three_mass: {leg_mas: 2}\n").find("leg_mas"), std::string::npos);
}

}  // namespace
}  // namespace stride::walking
