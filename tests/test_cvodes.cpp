// The CVODES integrator: closed-form solutions and sensitivities of the linear inverted
// pendulum and the harmonic oscillator (BDF and Adams); its sensitivities A, B, P on the shipped
// models against central differences of its own map; bad input, bad options and failures of
// the method name what went wrong and the stage; re-running a stage is bit-identical.
#include <gtest/gtest.h>

#include "test_support.hpp"
#include "integrator_test_models.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <stride/integrators/cvodes.hpp>
#include "model_samples.hpp"
#include <stride/catalogue/registry.hpp>
#include <stride/ocp/model.hpp>

namespace stride::integrators {
namespace {

using Vector = std::vector<double>;

template <int NX, int NU, int NP>
using TestModel = models::TestModelBase<NX, NU, NP>;

// The linear inverted pendulum c̈ = ω² (c − z), ω² = g / h_com; x = (c, ċ), u = z (the CoP).
struct Lipm : TestModel<2, 1, 0> {
  static constexpr std::string_view name = "lipm";
  double omega = std::sqrt(9.81 / 0.8);
  template <class T>
  void dynamics(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = (omega * omega) * (x[0] - u[0]);
  }
  // x(t) [2] and ∂x(t)/∂(c0, ċ0, z) [2 × 3], column-major:
  // c(t) = z + (c0 − z) cosh ωt + (ċ0/ω) sinh ωt, ċ(t) = (c0 − z) ω sinh ωt + ċ0 cosh ωt.
  void solution(const double* x0, double z, double t, double* x, double* S) const {
    const double ch = std::cosh(omega * t), sh = std::sinh(omega * t);
    x[0] = z + (x0[0] - z) * ch + x0[1] / omega * sh;
    x[1] = (x0[0] - z) * omega * sh + x0[1] * ch;
    const double s[6] = {ch, omega * sh, sh / omega, ch, 1 - ch, -omega * sh};
    std::copy_n(s, 6, S);
  }
};

// The harmonic oscillator ẍ = −ω² x, x = (position, velocity), p = ω; no control.
struct Oscillator : TestModel<2, 0, 1> {
  static constexpr std::string_view name = "oscillator";
  template <class T>
  void dynamics(const T* x, const T*, const T* p, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = -(p[0] * p[0]) * x[0];
  }
  // x(t) [2] and ∂x(t)/∂(x0, v0, ω) [2 × 3], column-major:
  // x(t) = x0 cos ωt + (v0/ω) sin ωt, v(t) = −x0 ω sin ωt + v0 cos ωt.
  static void solution(const double* x0, double omega, double t, double* x, double* S) {
    const double c = std::cos(omega * t), s = std::sin(omega * t), w = omega;
    x[0] = x0[0] * c + x0[1] / w * s;
    x[1] = -x0[0] * w * s + x0[1] * c;
    const double d[6] = {c, -w * s, s / w, c,
                         -x0[0] * t * s + x0[1] * (t * c / w - s / (w * w)),  // ∂x/∂ω
                         -x0[0] * (s + w * t * c) - x0[1] * t * s};           // ∂v/∂ω
    std::copy_n(d, 6, S);
  }
};

// x = (s, y): a clock ṡ = 1 and ẏ = −y, whose dynamics are NaN once s >= 0.5.
struct NanAfterHalfASecond : TestModel<2, 0, 0> {
  static constexpr std::string_view name = "nan_after_half_a_second";
  template <class T>
  void dynamics(const T* x, const T*, const T*, T* xdot) const {
    xdot[0] = T(1.0);
    xdot[1] = if_else(x[0] < T(0.5), -x[1], T(std::numeric_limits<double>::quiet_NaN()));
  }
};

static_assert(ocp::check_model<Lipm>() && ocp::check_model<Oscillator>() &&
              ocp::check_model<NanAfterHalfASecond>());

template <class M>
Cvodes make_cvodes(const M& model = {}, const CvodesOptions& options = {},
                   codegen::Backend backend = codegen::Backend::Jit) {
  return Cvodes(ContinuousDynamics::of(model, backend), options);
}

// x⁺ and [A B P] of one stage.
struct Stage {
  Vector x, A, B, P;
};
Stage run(Cvodes& cvodes, double h, const double* x, const double* u, const double* p, int stage = 0) {
  const auto n = [](int a, int b) { return static_cast<std::size_t>(a * b); };
  Stage r{Vector(n(cvodes.nx(), 1)), Vector(n(cvodes.nx(), cvodes.nx())), Vector(n(cvodes.nx(), cvodes.nu())),
          Vector(n(cvodes.nx(), cvodes.np()))};
  const Sensitivities s{r.A.data(), r.B.data(), r.P.data()};
  cvodes.integrate(stage, h, x, u, p, r.x.data(), &s);
  return r;
}

// max_i |a_i − b_i| / max(1, |b_i|).
double relative_error(const double* a, const double* b, int n) {
  double worst = 0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::fabs(a[i] - b[i]) / std::max(1.0, std::fabs(b[i])));
  return worst;
}

void record(const std::string& key, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  ::testing::Test::RecordProperty(key, text);
}


// ---------------------------------------------------------------------------------------------
// Closed forms, with the default rtol = atol = 1e-10. Errors are relative to max(1, |value|),
// for the state and every sensitivity: below 1e-7 over the pendulum's 0.8 s (measured 5e-9
// BDF, 1e-9 Adams), below 1e-7 per period on the oscillator, whose phase error accumulates
// (measured over 5 periods: 9e-8 BDF, 1e-8 Adams).

constexpr double kAnalyticTolerance = 1e-7;

constexpr CvodesMethod kMethods[] = {CvodesMethod::Bdf, CvodesMethod::Adams};
const char* method_name(CvodesMethod m) { return m == CvodesMethod::Bdf ? "bdf" : "adams"; }

TEST(Cvodes, LipmMatchesItsClosedFormAndSensitivities) {
  const Lipm model;
  for (const CvodesMethod method : kMethods) {
    SCOPED_TRACE(method_name(method));
    Cvodes cvodes = make_cvodes(model, {.method = method});
    const double h = 0.8, x0[2] = {0.1, 0.3}, z = 0.05;
    const Stage r = run(cvodes, h, x0, &z, nullptr);
    double x[2], S[6];  // S = [A B]
    model.solution(x0, z, h, x, S);
    const double state = relative_error(r.x.data(), x, 2);
    const double sens = std::max(relative_error(r.A.data(), S, 4), relative_error(r.B.data(), S + 4, 2));
    EXPECT_LT(state, kAnalyticTolerance);
    EXPECT_LT(sens, kAnalyticTolerance);
    record(std::string(method_name(method)) + "_state_error", state);
    record(std::string(method_name(method)) + "_sensitivity_error", sens);
  }
}

TEST(Cvodes, OscillatorOverFivePeriodsMatchesItsClosedFormAndSensitivities) {
  for (const CvodesMethod method : kMethods) {
    SCOPED_TRACE(method_name(method));
    Cvodes cvodes = make_cvodes(Oscillator{}, {.method = method});
    const double omega = 2 * std::numbers::pi, periods = 5, h = periods, x0[2] = {1.0, 0.5};
    const Stage r = run(cvodes, h, x0, nullptr, &omega);
    double x[2], S[6];  // S = [A P]
    Oscillator::solution(x0, omega, h, x, S);
    const double state = relative_error(r.x.data(), x, 2);
    const double sens = std::max(relative_error(r.A.data(), S, 4), relative_error(r.P.data(), S + 4, 2));
    EXPECT_LT(state, periods * kAnalyticTolerance);
    EXPECT_LT(sens, periods * kAnalyticTolerance);
    record(std::string(method_name(method)) + "_state_error", state);
    record(std::string(method_name(method)) + "_sensitivity_error", sens);
  }
}

// ---------------------------------------------------------------------------------------------
// Sensitivities of every shipped model against central differences of the CVODES map itself
// (sensitivities off), at tolerances tight enough (1e-12) that the differences mean something.
// The map is smooth only to about its local error, ~1e-12, so a difference step δ carries noise
// ~1e-12/δ: δ = 1e-5 relative keeps it near 1e-7 (δ = 1e-6 reaches 4e-7 on cart_pole), and the
// truncation error δ² stays far below.

template <class M>
class CvodesModel : public ::testing::Test {};
TYPED_TEST_SUITE(CvodesModel, testing::ShippedModels, testing::ModelName);

TYPED_TEST(CvodesModel, SensitivitiesMatchCentralDifferencesOfTheMap) {
  using M = TypeParam;
  Cvodes cvodes = make_cvodes(M{}, {.relative_tolerance = 1e-12, .absolute_tolerance = 1e-12, .max_steps = 100000});
  std::mt19937 rng(7);
  const double h = 0.1;
  double worst = 0;
  for (int trial = 0; trial < 3; ++trial) {
    auto pt = models::random_point(M{}, rng);
    const Stage r = run(cvodes, h, pt.x.data(), pt.u.data(), pt.p.data());
    // Column j of [A B P] against (F(q + δ e_j) − F(q − δ e_j)) / 2δ, δ = 1e-5 max(1, |q_j|).
    auto compare = [&](double& q, const Vector& sensitivity, int column) {
      const double saved = q, step = 1e-5 * std::max(1.0, std::fabs(q));
      Vector plus(M::nx), minus(M::nx), fd(M::nx);
      q = saved + step;
      cvodes.integrate(0, h, pt.x.data(), pt.u.data(), pt.p.data(), plus.data());
      q = saved - step;
      cvodes.integrate(0, h, pt.x.data(), pt.u.data(), pt.p.data(), minus.data());
      q = saved;
      for (std::size_t i = 0; i < fd.size(); ++i) fd[i] = (plus[i] - minus[i]) / (2 * step);
      const double e = relative_error(sensitivity.data() + column * M::nx, fd.data(), M::nx);
      EXPECT_LT(e, 1e-6) << M::name << " trial " << trial << " column " << column;
      worst = std::max(worst, e);
    };
    for (int j = 0; j < M::nx; ++j) compare(pt.x[static_cast<std::size_t>(j)], r.A, j);
    for (int j = 0; j < M::nu; ++j) compare(pt.u[static_cast<std::size_t>(j)], r.B, j);
    for (int j = 0; j < M::np; ++j) compare(pt.p[static_cast<std::size_t>(j)], r.P, j);
  }
  record("worst_sensitivity_error", worst);
}

// ---------------------------------------------------------------------------------------------
// Bad input and failures of the method.

TEST(Cvodes, NonFiniteInputAndBadStepNameTheEntryAndTheStage) {
  Cvodes cvodes = make_cvodes(Lipm{});
  double x[2] = {0.1, std::numeric_limits<double>::quiet_NaN()}, z = 0.0, out[2];
  EXPECT_EQ(testing::message_of([&] { cvodes.integrate(4, 0.1, x, &z, nullptr, out); }),
            "stage 4: cvodes on lipm: input x[1] is NaN");
  x[1] = 0.0;
  z = std::numeric_limits<double>::infinity();
  EXPECT_EQ(testing::message_of([&] { cvodes.integrate(5, 0.1, x, &z, nullptr, out); }),
            "stage 5: cvodes on lipm: input u[0] is inf");
  z = 0.0;
  for (const double h : {0.0, -0.1}) {
    const std::string m = testing::message_of([&] { cvodes.integrate(6, h, x, &z, nullptr, out); });
    EXPECT_TRUE(m.starts_with("stage 6: cvodes on lipm: step h = ")) << m;
    EXPECT_NE(m.find("must be positive"), std::string::npos) << m;
  }
}

TEST(Cvodes, NanFromTheModelMidIntervalEndsInAnErrorNamingTheStage) {
  Cvodes cvodes = make_cvodes(NanAfterHalfASecond{});
  const double x[2] = {0.0, 1.0};
  double out[2];
  cvodes.integrate(1, 0.4, x, nullptr, nullptr, out);  // before the threshold: fine
  EXPECT_NEAR(out[1], std::exp(-0.4), 1e-8);
  for (const bool with_sensitivities : {false, true}) {
    double A[4];
    const Sensitivities s{A, nullptr, nullptr};
    try {
      cvodes.integrate(2, 1.0, x, nullptr, nullptr, out, with_sensitivities ? &s : nullptr);
      ADD_FAILURE() << "no exception";
    } catch (const IntegrationError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.stage(), 2);
      EXPECT_TRUE(m.starts_with("stage 2: cvodes on nan_after_half_a_second: CVode failed with CV_")) << m;
      EXPECT_NE(m.find("non-finite at t = 0.5"), std::string::npos) << m;
    }
  }
}

TEST(Cvodes, MaxStepsReachedNamesTheFlagTheLimitAndTheStage) {
  Cvodes cvodes = make_cvodes(Oscillator{}, {.max_steps = 3});
  const double x[2] = {1.0, 0.0}, omega = 2 * std::numbers::pi;
  double out[2];
  const std::string m = testing::message_of([&] { cvodes.integrate(7, 10.0, x, nullptr, &omega, out); });
  EXPECT_TRUE(m.starts_with("stage 7: cvodes on oscillator: CVode failed with CV_TOO_MUCH_WORK (max_steps = 3 reached) at t = ")) << m;
}

TEST(Cvodes, BadOptionsAreRejectedNamingTheOption) {
  const auto rejected = [](const CvodesOptions& options) {
    try {
      make_cvodes(Lipm{}, options, codegen::Backend::Interpreter);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejected({.relative_tolerance = -1e-8}), "CvodesOptions: relative_tolerance = -1e-08 must be finite and >= 0");
  EXPECT_EQ(rejected({.relative_tolerance = nan}), "CvodesOptions: relative_tolerance = nan must be finite and >= 0");
  EXPECT_EQ(rejected({.absolute_tolerance = 0}), "CvodesOptions: absolute_tolerance = 0 must be finite and > 0");
  EXPECT_EQ(rejected({.max_steps = 0}), "CvodesOptions: max_steps = 0 must be positive");
  EXPECT_EQ(rejected({.max_order = 6}), "CvodesOptions: max_order = 6 must be 0 (the method's maximum) or 1..5 for BDF");
  EXPECT_EQ(rejected({.method = CvodesMethod::Adams, .max_order = 13}),
            "CvodesOptions: max_order = 13 must be 0 (the method's maximum) or 1..12 for Adams");
  EXPECT_EQ(rejected({.sensitivity_relative_tolerance = 1e-8}),
            "CvodesOptions: set both sensitivity_relative_tolerance and sensitivity_absolute_tolerance, or neither");
  EXPECT_EQ(rejected({.sensitivity_relative_tolerance = 1e-8, .sensitivity_absolute_tolerance = -1}),
            "CvodesOptions: sensitivity_absolute_tolerance = -1 must be finite and > 0");
  EXPECT_EQ(rejected({.method = CvodesMethod::Adams, .max_order = 12, .sensitivity_error_control = false,
                      .sensitivity_relative_tolerance = 1e-6, .sensitivity_absolute_tolerance = 1e-8}),
            "(accepted)");
}

// ---------------------------------------------------------------------------------------------
// Re-initialisation: a stage run again, after other stages with and without sensitivities,
// gives bit-identical results; the plain map agrees with the one run with sensitivities.

TEST(Cvodes, RerunningAStageIsBitIdentical) {
  const models::PointMass3d model;
  Cvodes cvodes = make_cvodes(model);
  std::mt19937 rng(3);
  const auto a = models::random_point(model, rng), b = models::random_point(model, rng);
  const double h = 0.1;
  const Stage first = run(cvodes, h, a.x.data(), a.u.data(), a.p.data());
  Vector plain_first(6), plain_again(6);
  cvodes.integrate(0, h, a.x.data(), a.u.data(), a.p.data(), plain_first.data());
  run(cvodes, 0.3, b.x.data(), b.u.data(), b.p.data());
  const Stage again = run(cvodes, h, a.x.data(), a.u.data(), a.p.data());
  cvodes.integrate(0, h, a.x.data(), a.u.data(), a.p.data(), plain_again.data());
  EXPECT_EQ(first.x, again.x);
  EXPECT_EQ(first.A, again.A);
  EXPECT_EQ(first.B, again.B);
  EXPECT_EQ(first.P, again.P);
  EXPECT_EQ(plain_first, plain_again);
  // The sensitivities take part in the error test, so the step sequences differ slightly.
  EXPECT_LT(relative_error(plain_first.data(), first.x.data(), 6), 1e-8);
}

// Only the blocks asked for are integrated: every subset of A, B, P gives each of its blocks
// as the full set does (to the tolerance: the error test sees other directions), in the
// right place, and switching back to the full set gives its first result bit for bit.
TEST(Cvodes, EverySubsetOfTheSensitivitiesAgreesWithTheFullSet) {
  const models::PointMass3d model;
  Cvodes cvodes = make_cvodes(model);
  std::mt19937 rng(5);
  const auto a = models::random_point(model, rng);
  const double h = 0.1;
  const Stage full = run(cvodes, h, a.x.data(), a.u.data(), a.p.data());
  for (int mask = 1; mask < 8; ++mask) {
    SCOPED_TRACE("blocks A" + std::string(mask & 1 ? "+" : "-") + " B" + (mask & 2 ? "+" : "-") + " P" +
                 (mask & 4 ? "+" : "-"));
    Stage part{Vector(6), Vector(36, -1.0), Vector(24, -1.0), Vector(48, -1.0)};
    const Sensitivities s{mask & 1 ? part.A.data() : nullptr, mask & 2 ? part.B.data() : nullptr,
                          mask & 4 ? part.P.data() : nullptr};
    cvodes.integrate(0, h, a.x.data(), a.u.data(), a.p.data(), part.x.data(), &s);
    EXPECT_LT(relative_error(part.x.data(), full.x.data(), 6), 1e-8);
    if (mask & 1) { EXPECT_LT(relative_error(part.A.data(), full.A.data(), 36), 1e-7); }
    if (mask & 2) { EXPECT_LT(relative_error(part.B.data(), full.B.data(), 24), 1e-7); }
    if (mask & 4) { EXPECT_LT(relative_error(part.P.data(), full.P.data(), 48), 1e-7); }
    // A block not asked for is not written.
    if (!(mask & 1)) { EXPECT_EQ(part.A, Vector(36, -1.0)); }
    if (!(mask & 2)) { EXPECT_EQ(part.B, Vector(24, -1.0)); }
    if (!(mask & 4)) { EXPECT_EQ(part.P, Vector(48, -1.0)); }
  }
  const Stage again = run(cvodes, h, a.x.data(), a.u.data(), a.p.data());
  EXPECT_EQ(full.x, again.x);
  EXPECT_EQ(full.A, again.A);
  EXPECT_EQ(full.B, again.B);
  EXPECT_EQ(full.P, again.P);
}

}  // namespace
}  // namespace stride::integrators
