// Fixed-step explicit Runge–Kutta: convergence orders on an ODE with a known solution, RK4
// exactness on the jerk triple integrator (2.38), sensitivities of the traced discrete map
// against central finite differences for every shipped model, and the error paths.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cmath>
#include <random>

#include "integrator_test_models.hpp"
#include <stride/integrators/erk.hpp>
#include "model_samples.hpp"
#include <stride/catalogue/registry.hpp>

namespace stride::integrators {
namespace {


// Least-squares slope of log(error) over log(step).
double slope(const std::vector<double>& steps, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double lx = std::log(steps[i]), ly = std::log(errors[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Erk, ConvergenceOrdersOnTheLogisticEquation) {
  const double x0 = 0.1, rate = 3.0, h = 1.0;
  const double exact = models::Logistic::solution(x0, rate, h);
  for (const ButcherTable& table : {ButcherTable::euler(), ButcherTable::midpoint(), ButcherTable::heun(), ButcherTable::rk4()}) {
    std::vector<double> steps, errors;
    for (int substeps : {4, 8, 16, 32, 64}) {
      auto erk = make_erk(models::Logistic{}, {table, substeps, codegen::Backend::Interpreter});
      double x_next = 0;
      erk->integrate(0, h, &x0, &rate, nullptr, &x_next);
      steps.push_back(h / substeps);
      errors.push_back(std::fabs(x_next - exact));
    }
    const double measured = slope(steps, errors);
    EXPECT_NEAR(measured, table.order, 0.2) << table.name << ": measured order " << measured;
    RecordProperty(table.name + "_order", std::to_string(measured));
  }
}

TEST(Erk, Rk4IsExactOnTheJerkTripleIntegrator) {
  // Constant jerk gives a cubic: RK4 reproduces Ā x + B̄ u of (2.38) to round-off.
  const models::JerkPointMass model;
  auto erk = make_erk(model, {ButcherTable::rk4(), 1, codegen::Backend::Interpreter});
  std::mt19937 rng(5);
  for (double T : {0.1, 0.8}) {
    const auto pt = models::random_point(model, rng);
    std::array<double, 6> next{};
    std::array<double, 36> A{};
    std::array<double, 12> B{};
    Sensitivities s{A.data(), B.data(), nullptr};
    erk->integrate(0, T, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);
    const double Abar[3][3] = {{1, T, T * T / 2}, {0, 1, T}, {0, 0, 1}};
    const double Bbar[3] = {T * T * T / 6, T * T / 2, T};
    for (int axis = 0; axis < 2; ++axis)
      for (int i = 0; i < 3; ++i) {
        double expected = Bbar[i] * pt.u[static_cast<std::size_t>(axis)];
        for (int j = 0; j < 3; ++j) expected += Abar[i][j] * pt.x[static_cast<std::size_t>(3 * axis + j)];
        EXPECT_NEAR(next[static_cast<std::size_t>(3 * axis + i)], expected, 1e-13 * (1 + std::fabs(expected)));
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(A[static_cast<std::size_t>((3 * axis + j) * 6 + 3 * axis + i)], Abar[i][j], 1e-13);
        EXPECT_NEAR(B[static_cast<std::size_t>(axis * 6 + 3 * axis + i)], Bbar[i], 1e-13);
      }
  }
}

// Central differences of the map F itself, against its sensitivities A, B, P.
template <class M>
double worst_sensitivity_error(Integrator& integrator, const models::Point<M>& pt, double h) {
  constexpr int nx = M::nx, nu = M::nu, np = M::np;
  std::vector<double> next(nx), A(nx * nx), B(nx * nu), P(nx * np);
  Sensitivities s{A.data(), B.data(), P.data()};
  integrator.integrate(0, h, pt.x.data(), pt.u.data(), pt.p.data(), next.data(), &s);
  double worst = 0;
  auto point = pt;
  auto check = [&](double* coordinate, const std::vector<double>& sens, int column) {
    const double step = 1e-6 * std::max(1.0, std::fabs(*coordinate));
    const double saved = *coordinate;
    std::vector<double> plus(nx), minus(nx);
    *coordinate = saved + step;
    integrator.integrate(0, h, point.x.data(), point.u.data(), point.p.data(), plus.data());
    *coordinate = saved - step;
    integrator.integrate(0, h, point.x.data(), point.u.data(), point.p.data(), minus.data());
    *coordinate = saved;
    for (int i = 0; i < nx; ++i) {
      const double fd = (plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) / (2 * step);
      const double exact = sens[static_cast<std::size_t>(column * nx + i)];
      worst = std::max(worst, std::fabs(fd - exact) / std::max(1.0, std::fabs(exact)));
    }
  };
  for (int j = 0; j < nx; ++j) check(&point.x[static_cast<std::size_t>(j)], A, j);
  for (int j = 0; j < nu; ++j) check(&point.u[static_cast<std::size_t>(j)], B, j);
  for (int j = 0; j < np; ++j) check(&point.p[static_cast<std::size_t>(j)], P, j);
  return worst;
}

template <class M>
class ErkModel : public ::testing::Test {};
TYPED_TEST_SUITE(ErkModel, testing::ShippedModels, testing::ModelName);

TYPED_TEST(ErkModel, SensitivitiesMatchCentralDifferencesOfTheMap) {
  using M = TypeParam;
  // The interpreter: the JIT is checked against it below, and compiling the chain maps is slow.
  auto erk = make_erk(M{}, {ButcherTable::rk4(), 2, codegen::Backend::Interpreter});
  std::mt19937 rng(21);
  for (int trial = 0; trial < 3; ++trial) {
    const auto pt = models::random_point(M{}, rng);
    const double h = 0.05;
    EXPECT_LT(worst_sensitivity_error<M>(*erk, pt, h), 1e-6) << M::name;
  }
}

TEST(Erk, InterpreterAndJitGiveTheSameMap) {
  const models::PointMass3d model;
  auto jit = make_erk(model, {ButcherTable::rk4(), 2, codegen::Backend::Jit});
  auto interpreted = make_erk(model, {ButcherTable::rk4(), 2, codegen::Backend::Interpreter});
  std::mt19937 rng(2);
  const auto pt = models::random_point(model, rng);
  std::array<double, 6> a{}, b{};
  std::array<double, 36> Aa{}, Ab{};
  Sensitivities sa{Aa.data(), nullptr, nullptr}, sb{Ab.data(), nullptr, nullptr};
  jit->integrate(0, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), a.data(), &sa);
  interpreted->integrate(0, 0.1, pt.x.data(), pt.u.data(), pt.p.data(), b.data(), &sb);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)], 1e-13 * (1 + std::fabs(b[static_cast<std::size_t>(i)])));
  for (int i = 0; i < 36; ++i) EXPECT_NEAR(Aa[static_cast<std::size_t>(i)], Ab[static_cast<std::size_t>(i)], 1e-12 * (1 + std::fabs(Ab[static_cast<std::size_t>(i)])));
}

TEST(Erk, BadInputNamesTheStage) {
  auto erk = make_erk(models::CartPole{}, {ButcherTable::rk4(), 1, codegen::Backend::Interpreter});
  std::array<double, 4> x = {0, 1, 0, 0}, next{};
  double u = 0;
  x[2] = std::nan("");
  EXPECT_NE(testing::message_of([&] { erk->integrate(3, 0.1, x.data(), &u, nullptr, next.data()); }).find("stage 3: erk on cart_pole: input x[2] is NaN"), std::string::npos);
  x[2] = 0;
  u = INFINITY;
  EXPECT_NE(testing::message_of([&] { erk->integrate(4, 0.1, x.data(), &u, nullptr, next.data()); }).find("stage 4: erk on cart_pole: input u[0] is inf"), std::string::npos);
  u = 0;
  for (double h : {0.0, -0.1, std::nan("")})
    EXPECT_NE(testing::message_of([&] { erk->integrate(5, h, x.data(), &u, nullptr, next.data()); }).find("stage 5: erk on cart_pole: step h"), std::string::npos) << h;
}

TEST(Erk, NanFromTheModelMidIntegrationIsAnError) {
  auto erk = make_erk(models::NanAboveOne{}, {ButcherTable::rk4(), 4, codegen::Backend::Interpreter});
  const double x0 = 0.5, u = 0.1;
  double next = 0;
  erk->integrate(0, 0.2, &x0, &u, nullptr, &next);  // stays below 1: fine
  EXPECT_TRUE(std::isfinite(next));
  const std::string m = testing::message_of([&] { erk->integrate(7, 2.0, &x0, &u, nullptr, &next); });
  EXPECT_NE(m.find("stage 7: erk on nan_above_one: the state became non-finite"), std::string::npos) << m;
}

TEST(Erk, InvalidTablesAndSubstepsAreRejected) {
  ButcherTable implicit = ButcherTable::heun();
  implicit.a[1] = 0.5;  // a(0,1): not explicit
  EXPECT_NE(testing::message_of([&] { (void)make_erk(models::CartPole{}, {implicit, 1, codegen::Backend::Interpreter}); }).find("not an explicit method"), std::string::npos);
  EXPECT_NE(testing::message_of([&] { (void)make_erk(models::CartPole{}, {ButcherTable::rk4(), 0, codegen::Backend::Interpreter}); }).find("substeps = 0"), std::string::npos);
  EXPECT_NE(testing::message_of([] { (void)ButcherTable::by_name("rk5"); }).find("known: euler, midpoint, heun, rk4"), std::string::npos);
}

}  // namespace
}  // namespace stride::integrators
