#pragma once
// A planar quadrotor: a rigid body in the vertical (y, z) plane, tilted by θ, lifted by two
// rotors at ±arm from its centre, each pushing along the body's axis with u1 (left), u2 (right):
//   m ÿ = −(u1 + u2) sin θ,   m z̈ = (u1 + u2) cos θ − m g,   I θ̈ = arm (u2 − u1).
// Not a thesis model: the model of stride's worked example (examples/README.md).
#include <array>
#include <cmath>
#include <string_view>

#include <stride/ocp/model.hpp>

namespace example {

using namespace stride::math;  // abs, sin, if_else … for doubles and traced values alike

struct Quadrotor {
  static constexpr std::string_view name = "quadrotor";
  // x = (y, z, θ, ẏ, ż, θ̇); u = (u1, u2) [N]; p = the target (y*, z*) [m].
  static constexpr int nx = 6, nu = 2, np = 2;
  // r = (x − target [6], u − hover [2]); terminal r = x − target [6].
  static constexpr int nr = 8, nr_terminal = 6;
  static constexpr int nh = 0;

  double mass = 1.0;      // m [kg]
  double inertia = 0.02;  // I [kg m²]
  double arm = 0.25;      // [m]
  double gravity = 9.81;  // g [m/s²]
  double max_thrust = 10.0;                 // 0 <= u_i <= max_thrust [N]
  double max_tilt = 1.0;                    // |θ| <= max_tilt [rad]
  std::array<double, nx> state_weights = {10.0, 10.0, 1.0, 1.0, 1.0, 0.1};
  double thrust_weight = 0.1;

  double hover_thrust() const { return 0.5 * mass * gravity; }

  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    const T thrust = u[0] + u[1];
    xdot[0] = x[3];
    xdot[1] = x[4];
    xdot[2] = x[5];
    xdot[3] = -thrust * sin(x[2]) / mass;
    xdot[4] = thrust * cos(x[2]) / mass - gravity;
    xdot[5] = arm * (u[1] - u[0]) / inertia;
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    terminal_residual(x, p, r);
    r[6] = u[0] - hover_thrust();
    r[7] = u[1] - hover_thrust();
  }

  template <class T>
  void terminal_residual(const T* x, const T* p, T* r) const {
    r[0] = x[0] - p[0];
    r[1] = x[1] - p[1];
    for (int i = 2; i < nx; ++i) r[i] = x[i];
  }

  template <class T>
  void path_constraints(const T* /*x*/, const T* /*u*/, const T* /*p*/, T* /*h*/) const {}

  stride::ocp::Bounds<nx, nu, nh> bounds() const {
    stride::ocp::Bounds<nx, nu, nh> b;
    b.x_lower[2] = -max_tilt;
    b.x_upper[2] = max_tilt;
    b.u_lower = {0.0, 0.0};
    b.u_upper = {max_thrust, max_thrust};
    return b;
  }

  std::array<double, nr> stage_weights() const {
    std::array<double, nr> w{};
    for (int i = 0; i < nx; ++i) w[i] = state_weights[i];
    w[6] = w[7] = thrust_weight;
    return w;
  }
  std::array<double, nr_terminal> terminal_weights() const {
    std::array<double, nr_terminal> w = state_weights;
    for (double& wi : w) wi *= 10.0;
    return w;
  }
};

static_assert(stride::ocp::check_model<Quadrotor>());

}  // namespace example
