// Exact LTI discretisation: Ā, B̄ of the jerk-controlled point mass equal (2.38); the
// prediction matrices equal the closed forms (2.44)–(2.46) as corrected in DESIGN.md
// ("Known slips"); sensitivities; models that wrongly claim to be LTI are refused.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <random>

#include <stride/integrators/erk.hpp>
#include <stride/integrators/exact_lti.hpp>
#include "model_samples.hpp"

namespace stride::integrators {
namespace {

constexpr double kT = 0.1;  // sample duration T [s], §2.3
constexpr int kN = 16;      // horizon N

// The x-axis block of the jerk model: state (c, ċ, c̈), control the jerk.
ZeroOrderHold x_axis(const ExactLti& lti, double T) {
  const ZeroOrderHold full = zero_order_hold(lti.A(), lti.B(), T);
  return {full.A.topLeftCorner(3, 3), full.B.topLeftCorner(3, 1)};
}

TEST(ExactLti, JerkModelReproducesTheDiscreteDynamics238) {
  const models::JerkPointMass model;
  auto lti = make_exact_lti(model);
  for (double T : {kT, 0.8}) {
    const ZeroOrderHold d = zero_order_hold(lti->A(), lti->B(), T);
    Eigen::Matrix3d Abar;
    Abar << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
    const Eigen::Vector3d Bbar(T * T * T / 6, T * T / 2, T);
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_LE((d.A.block(3 * axis, 3 * axis, 3, 3) - Abar).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((d.B.block(3 * axis, axis, 3, 1) - Bbar).cwiseAbs().maxCoeff(), 1e-12);
    }
    // The axes do not couple.
    EXPECT_EQ(d.A.block(0, 3, 3, 3).norm(), 0.0);
    EXPECT_EQ(d.B.block(0, 1, 3, 1).norm(), 0.0);
  }
}

TEST(ExactLti, PredictionMatricesEqualTheClosedForms244to246) {
  const models::JerkPointMass model;
  auto lti = make_exact_lti(model);
  const ZeroOrderHold d = x_axis(*lti, kT);
  const double T = kT, hg = model.com_height / model.gravity;
  // Output rows: position, velocity, CoP z = c − (h/g) c̈ (appendix-A convention).
  const Eigen::RowVector3d position(1, 0, 0), velocity(0, 1, 0), cop(1, 0, -hg);
  const Prediction p = lti_prediction(d, position, kN), v = lti_prediction(d, velocity, kN),
                   z = lti_prediction(d, cop, kN);
  Eigen::MatrixXd Sp(kN, 3), Sv(kN, 3), Sz(kN, 3), Up = Eigen::MatrixXd::Zero(kN, kN),
                  Uv = Eigen::MatrixXd::Zero(kN, kN), Uz = Eigen::MatrixXd::Zero(kN, kN);
  for (int row = 0; row < kN; ++row) {
    const double k = row + 1;  // row k predicts sample i + k
    Sp.row(row) << 1, k * T, k * k * T * T / 2;                              // (2.44)
    Sv.row(row) << 0, 1, k * T;                                              // (2.45)
    Sz.row(row) << 1, k * T, k * k * T * T / 2 - hg;                         // (2.46)
    for (int col = 0; col <= row; ++col) {
      const double m = row - col;  // the jerk of sample i + col acts for m + 1 samples
      Up(row, col) = (1 + 3 * m + 3 * m * m) * T * T * T / 6;                // (2.44), corrected
      Uv(row, col) = (1 + 2 * m) * T * T / 2;                                // (2.45)
      Uz(row, col) = (1 + 3 * m + 3 * m * m) * T * T * T / 6 - T * hg;       // (2.46)
    }
  }
  // The corrected corner entries of DESIGN.md: (1 − 3N + 3N²) T³/6 and (2N − 1) T²/2.
  EXPECT_NEAR(Up(kN - 1, 0), (1 - 3 * kN + 3 * kN * kN) * T * T * T / 6, 1e-15);
  EXPECT_NEAR(Uv(kN - 1, 0), (2 * kN - 1) * T * T / 2, 1e-15);
  EXPECT_LE((p.S - Sp).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((p.U - Up).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((v.S - Sv).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((v.U - Uv).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((z.S - Sz).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((z.U - Uz).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ExactLti, AgreesWithRk4AndHasExactSensitivities) {
  const models::JerkPointMass model;
  auto lti = make_exact_lti(model);
  auto rk4 = make_erk(model, {ButcherTable::rk4(), 1, codegen::Backend::Interpreter});
  std::mt19937 rng(4);
  const auto pt = models::random_point(model, rng);
  std::array<double, 6> a{}, b{};
  std::array<double, 36> Aa{}, Ab{};
  std::array<double, 12> Ba{}, Bb{};
  std::array<double, 24> Pa{};
  Pa.fill(1.0);
  Sensitivities sa{Aa.data(), Ba.data(), Pa.data()}, sb{Ab.data(), Bb.data(), nullptr};
  lti->integrate(2, kT, pt.x.data(), pt.u.data(), pt.p.data(), a.data(), &sa);
  rk4->integrate(2, kT, pt.x.data(), pt.u.data(), pt.p.data(), b.data(), &sb);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)], 1e-13);
  for (int i = 0; i < 36; ++i) EXPECT_NEAR(Aa[static_cast<std::size_t>(i)], Ab[static_cast<std::size_t>(i)], 1e-13);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(Ba[static_cast<std::size_t>(i)], Bb[static_cast<std::size_t>(i)], 1e-13);
  for (double v : Pa) EXPECT_EQ(v, 0.0);  // the dynamics do not depend on p
  // Linear map: central differences are exact up to round-off.
  auto x = pt.x;
  for (int j = 0; j < 6; ++j) {
    std::array<double, 6> plus{}, minus{};
    x[static_cast<std::size_t>(j)] += 1e-3;
    lti->integrate(0, kT, x.data(), pt.u.data(), pt.p.data(), plus.data());
    x[static_cast<std::size_t>(j)] -= 2e-3;
    lti->integrate(0, kT, x.data(), pt.u.data(), pt.p.data(), minus.data());
    x[static_cast<std::size_t>(j)] += 1e-3;
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR((plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) / 2e-3, Aa[static_cast<std::size_t>(j * 6 + i)], 1e-9);
  }
}

// Models that claim linear_time_invariant falsely.
struct NonlinearClaimsLti : models::CartPole {
  static constexpr bool linear_time_invariant = true;
};
struct AffineClaimsLti : models::JerkPointMass {
  template <class T>
  void dynamics(const T* x, const T* u, const T* p, T* xdot) const {
    JerkPointMass::dynamics(x, u, p, xdot);
    xdot[2] += 1.0;
  }
};


TEST(ExactLti, FalseClaimsAreRefused) {
  EXPECT_NE(testing::message_of([] { (void)make_exact_lti(NonlinearClaimsLti{}); }).find("not constant"), std::string::npos);
  EXPECT_NE(testing::message_of([] { (void)make_exact_lti(AffineClaimsLti{}); }).find("affine"), std::string::npos);
  static_assert(!LinearTimeInvariant<models::CartPole>);
  static_assert(LinearTimeInvariant<models::JerkPointMass>);
}

TEST(ExactLti, BadInputNamesTheStage) {
  auto lti = make_exact_lti(models::JerkPointMass{});
  std::array<double, 6> x{}, next{};
  std::array<double, 2> u = {0, std::nan("")};
  std::array<double, 4> p{};
  EXPECT_NE(testing::message_of([&] { lti->integrate(9, kT, x.data(), u.data(), p.data(), next.data()); }).find("stage 9: exact-lti on jerk_point_mass: input u[1] is NaN"), std::string::npos);
  u[1] = 0;
  EXPECT_NE(testing::message_of([&] { lti->integrate(1, 0.0, x.data(), u.data(), p.data(), next.data()); }).find("stage 1"), std::string::npos);
}

}  // namespace
}  // namespace stride::integrators
