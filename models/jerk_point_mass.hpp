#pragma once
// The jerk-controlled linear inverted pendulum of chapter 2 (appendix A, (2.36)–(2.39)):
// per horizontal axis a triple integrator in (c, ċ, c̈) driven by the CoM jerk, with the CoM
// kept at the constant height h. As a continuous model ẋ = f(x, u) it is exactly LTI, so its
// exact discretisation with piecewise-constant jerk reproduces Ā, B̄ of (2.38).
//
// Sign convention (DESIGN.md "Known slips"): gravity is the positive magnitude g = 9.81 and the
// CoP is z = c − (h/g) c̈, the convention of appendix A's S_z, U_z. The printed (2.39),
// (1 0 h/g), belongs to chapter 2.1's g = −9.81.
#include <array>
#include <string_view>

#include <stride/ocp/model.hpp>

namespace stride::models {

struct JerkPointMass {
  static constexpr std::string_view name = "jerk_point_mass";
  // x = (c^x, ċ^x, c̈^x, c^y, ċ^y, c̈^y); u = (jerk^x, jerk^y);
  // p = (v_ref^x, v_ref^y, foot^x, foot^y), the velocity reference and the support-foot centre.
  static constexpr int nx = 6, nu = 2, np = 4;
  // r = (ċ − v_ref [2], jerk [2], z − foot [2]); terminal r = ċ − v_ref [2].
  static constexpr int nr = 6, nr_terminal = 2;
  static constexpr int nh = 2;  // CoP relative to the foot centre, z − foot [2]
  // ẋ = A x + B u: integrators/exact_lti.hpp discretises it exactly, (2.35)/(2.38).
  static constexpr bool linear_time_invariant = true;

  double com_height = 0.814;  // h [m]
  double gravity = 9.81;      // g [m/s²], positive magnitude
  // Weights of ½ Σ w r², objective (2.47).
  double velocity_weight = 1.0;  // (2.26)
  double jerk_weight = 1e-6;     // α, (2.27)
  double cop_weight = 1e-6;      // β, (2.28)
  // Sole 0.2172 m long (x) and 0.138 m wide (y); the CoP stays `cop_margin` inside its edges.
  double sole_length = 0.2172;
  double sole_width = 0.138;
  double cop_margin = 0.03;

  // Triple integrator per axis: d/dt (c, ċ, c̈) = (ċ, c̈, jerk), the continuous form of (2.36).
  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    for (int axis = 0; axis < 2; ++axis) {
      const int i = 3 * axis;
      xdot[i] = x[i + 1];
      xdot[i + 1] = x[i + 2];
      xdot[i + 2] = u[axis];
    }
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    for (int axis = 0; axis < 2; ++axis) {
      const int i = 3 * axis;
      r[axis] = x[i + 1] - p[axis];            // velocity tracking (2.26)
      r[2 + axis] = u[axis];                   // jerk (2.27)
      r[4 + axis] = cop(x + i) - p[2 + axis];  // CoP centring (2.28)
    }
  }

  template <class T>
  void terminal_residual(const T* x, const T* p, T* r) const {
    for (int axis = 0; axis < 2; ++axis) r[axis] = x[3 * axis + 1] - p[axis];
  }

  // CoP relative to the support-foot centre; bounded to the shrunk sole in bounds().
  template <class T>
  void path_constraints(const T* x, const T* /*u*/, const T* p, T* h) const {
    for (int axis = 0; axis < 2; ++axis) h[axis] = cop(x + 3 * axis) - p[2 + axis];
  }

  ocp::Bounds<nx, nu, nh> bounds() const {
    ocp::Bounds<nx, nu, nh> b;
    const double half_x = 0.5 * sole_length - cop_margin;
    const double half_y = 0.5 * sole_width - cop_margin;
    b.h_lower = {-half_x, -half_y};
    b.h_upper = {half_x, half_y};
    return b;
  }

  std::array<double, nr> stage_weights() const {
    return {velocity_weight, velocity_weight, jerk_weight, jerk_weight, cop_weight, cop_weight};
  }
  std::array<double, nr_terminal> terminal_weights() const {
    return {velocity_weight, velocity_weight};
  }

  /// CoP of one axis from its (c, ċ, c̈): z = c − (h/g) c̈ (appendix-A convention, see top).
  template <class T>
  T cop(const T* axis_state) const {
    return axis_state[0] - (com_height / gravity) * axis_state[2];
  }
};

static_assert(ocp::check_model<JerkPointMass>());

}  // namespace stride::models
