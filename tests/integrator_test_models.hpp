#pragma once
// Small models with analytic solutions, for integrator tests.
#include <array>
#include <cmath>
#include <string_view>

#include <stride/ocp/model.hpp>

namespace stride::models {

/// Shared boilerplate: no residual rows beyond the state, no constraints, no bounds.
template <int NX, int NU, int NP = 0>
struct TestModelBase {
  static constexpr int nx = NX, nu = NU, np = NP, nr = NX, nr_terminal = NX, nh = 0;
  template <class T>
  void stage_residual(const T* x, const T*, const T*, T* r) const {
    for (int i = 0; i < NX; ++i) r[i] = x[i];
  }
  template <class T>
  void terminal_residual(const T* x, const T*, T* r) const {
    for (int i = 0; i < NX; ++i) r[i] = x[i];
  }
  template <class T>
  void path_constraints(const T*, const T*, const T*, T*) const {}
  ocp::Bounds<NX, NU, 0> bounds() const { return {}; }
  std::array<double, NX> stage_weights() const { return ocp::Bounds<NX, NU, 0>::template filled<NX>(1.0); }
  std::array<double, NX> terminal_weights() const { return stage_weights(); }
};

/// Logistic growth ẋ = u x (1 − x); x(t) = 1 / (1 + (1/x0 − 1) e^{−u t}).
struct Logistic : TestModelBase<1, 1> {
  static constexpr std::string_view name = "logistic";
  template <class T>
  void dynamics(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = u[0] * x[0] * (1.0 - x[0]);
  }
  static double solution(double x0, double u, double t) {
    return 1.0 / (1.0 + (1.0 / x0 - 1.0) * std::exp(-u * t));
  }
};

/// Dynamics that return NaN once x crosses 1: sqrt(1 − x) with ẋ = 1.
struct NanAboveOne : TestModelBase<1, 1> {
  static constexpr std::string_view name = "nan_above_one";
  template <class T>
  void dynamics(const T* x, const T* u, const T*, T* xdot) const {
    xdot[0] = 1.0 + u[0] * sqrt(1.0 - x[0]);
  }
};

static_assert(ocp::check_model<Logistic>());
static_assert(ocp::check_model<NanAboveOne>());

}  // namespace stride::models
