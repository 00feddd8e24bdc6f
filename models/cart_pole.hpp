#pragma once
// The cart-pole swing-up benchmark (the pendulum on a cart of acados' getting-started
// example): a cart of mass M on a rail, pushed by a horizontal force F, carrying a pole of
// length l with a point mass m at its tip. θ = 0 is upright, θ = π hanging; the tip sits at
// (p − l sin θ, l cos θ). Not from the thesis: a small nonlinear model for solver tests.
#include <array>
#include <string_view>

#include <stride/ocp/model.hpp>

namespace stride::models {

struct CartPole {
  static constexpr std::string_view name = "cart_pole";
  // x = (p, θ, v, ω): cart position, pole angle, their rates; u = (F) [N].
  static constexpr int nx = 4, nu = 1, np = 0;
  // r = (x [4], u [1]); terminal r = x [4].
  static constexpr int nr = 5, nr_terminal = 4;
  static constexpr int nh = 0;

  double cart_mass = 1.0;    // M [kg]
  double pole_mass = 0.1;    // m [kg]
  double pole_length = 0.8;  // l [m]
  double gravity = 9.81;     // g [m/s²]
  double max_force = 80.0;   // |F| <= max_force [N]
  // Weights of ½ Σ w r², twice the usual Q = diag(1e3, 1e3, 1e-2, 1e-2), R = 1e-2, so that
  // ½ Σ w r² = xᵀQx + uᵀRu (acados writes the same cost as ½‖r‖²_W with W = 2 diag(Q, R)).
  std::array<double, 4> state_weights = {2e3, 2e3, 2e-2, 2e-2};
  double force_weight = 2e-2;

  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    const double M = cart_mass, m = pole_mass, l = pole_length, g = gravity;
    const T sin_theta = sin(x[1]), cos_theta = cos(x[1]);
    const T omega = x[3], force = u[0];
    const T den = M + m - m * cos_theta * cos_theta;
    xdot[0] = x[2];
    xdot[1] = omega;
    xdot[2] = (-m * l * sin_theta * omega * omega + m * g * cos_theta * sin_theta + force) / den;
    xdot[3] = (-m * l * cos_theta * sin_theta * omega * omega + force * cos_theta +
               (M + m) * g * sin_theta) /
              (l * den);
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* /*p*/, T* r) const {
    for (int i = 0; i < nx; ++i) r[i] = x[i];
    r[nx] = u[0];
  }

  template <class T>
  void terminal_residual(const T* x, const T* /*p*/, T* r) const {
    for (int i = 0; i < nx; ++i) r[i] = x[i];
  }

  template <class T>
  void path_constraints(const T* /*x*/, const T* /*u*/, const T* /*p*/, T* /*h*/) const {}

  ocp::Bounds<nx, nu, nh> bounds() const {
    ocp::Bounds<nx, nu, nh> b;
    b.u_lower = {-max_force};
    b.u_upper = {max_force};
    return b;
  }

  std::array<double, nr> stage_weights() const {
    return {state_weights[0], state_weights[1], state_weights[2], state_weights[3], force_weight};
  }
  std::array<double, nr_terminal> terminal_weights() const { return state_weights; }

  /// Total energy ½(M+m)v² − m l cos θ v ω + ½ m l² ω² + m g l cos θ; dE/dt = F v.
  double energy(const double* x) const {
    const double M = cart_mass, m = pole_mass, l = pole_length;
    const double c = std::cos(x[1]), v = x[2], w = x[3];
    return 0.5 * (M + m) * v * v - m * l * c * v * w + 0.5 * m * l * l * w * w +
           m * gravity * l * c;
  }
};

static_assert(ocp::check_model<CartPole>());

}  // namespace stride::models
