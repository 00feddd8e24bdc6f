#pragma once
// The 3D point mass of §4.3, controlled by the vertical contact forces at the four corners of
// a rigid, axis-aligned rectangular foot whose contact points share the height p_c^z
// ((4.24)–(4.26)). Dynamics (4.30)–(4.32) with two corrections (DESIGN.md "Known slips"):
//  - gravity is the positive magnitude g = 9.81, so c̈^z = Σf/m − g; the thesis writes + g with
//    g = −9.81;
//  - the term c^x Σf gets the same 1/m as Σ p^x f:
//      c̈^x = (c^x Σf − Σ p_k^x f_k) / (m (c^z − p_c^z)) = Σf (c^x − z^x) / (m (c^z − p_c^z)),
//    with z the CoP, z^x = Σ p_k^x f_k / Σf; likewise for y.
// Costs: leg length (4.35), force rate (4.36), the SLIP compliance term (4.43) (models/slip.hpp;
// off with β = 0, the default), terminal CoM-above-foot term (4.37)/(4.39).
#include <array>
#include <string_view>

#include <stride/models/leg_costs.hpp>
#include <stride/models/slip.hpp>
#include <stride/ocp/model.hpp>

namespace stride::models {

struct PointMass3d {
  static constexpr std::string_view name = "point_mass_3d";
  // x = (c^x, c^y, c^z, ċ^x, ċ^y, ċ^z); u = (f_0, f_1, f_2, f_3), vertical corner forces [N];
  // p = (foot^x, foot^y, foot^z = p_c^z, at_rest, u_prev[4]): the foot centre, whether the
  // horizon ends standing (terminal stage only, models/leg_costs.hpp) and the previous
  // sample's forces for the force-rate term (4.36).
  static constexpr int nx = 6, nu = 4, np = 8;
  static constexpr int at_rest_parameter = 3;
  // r = (‖c − p_foot‖ − l0, u − u_prev [4], SLIP (4.43) [3]); terminal r = (c − p_foot −
  // (0, 0, l0) [3], at_rest · ċ [3]).
  static constexpr int nr = 8, nr_terminal = 6;
  static constexpr int nh = 0;

  double mass = 50.0;         // m [kg], §4.3.1
  double gravity = 9.81;      // g [m/s²], positive magnitude
  double leg_length = 1.0;    // l0 [m], nominal leg length
  double foot_length = 0.20;  // along x [m]
  double foot_width = 0.10;   // along y [m]
  // Each corner force is bounded by 0 <= f_k <= max_force_factor · m g ((4.34), (4.41): the
  // thesis leaves u_max open; twice the body weight on a single corner never binds in walking).
  double max_force_factor = 2.0;
  // Weights of ½ Σ w r². (4.38) writes the leg-length term without the ½ of the others; with
  // weight 1 here it is half as strong relative to α and γ as printed there.
  double leg_length_weight = 1.0;   // (4.35)
  double force_rate_weight = 1e-8;  // α, (4.36)
  double terminal_weight = 1e3;     // γ, (4.37)
  SlipTerm slip;                    // k, β and the target of (4.43)

  /// Corner k's offset from the foot centre, in units of (foot_length/2, foot_width/2):
  /// 0 front-left (+x, +y), 1 front-right (+x, −y), 2 rear-right (−x, −y), 3 rear-left (−x, +y).
  static constexpr std::array<std::array<double, 2>, 4> kCornerSigns = {
      {{1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0}, {-1.0, 1.0}}};

  template <class T>
  void dynamics(const T* x, const T* u, const T* p, T* xdot) const {
    // Σf and the first moments Σ p_k f_k of the corner forces.
    T force_sum = u[0];
    T moment[2] = {corner(p, 0, 0) * u[0], corner(p, 0, 1) * u[0]};
    for (int k = 1; k < 4; ++k) {
      force_sum = force_sum + u[k];
      for (int axis = 0; axis < 2; ++axis) moment[axis] = moment[axis] + corner(p, k, axis) * u[k];
    }
    const T height_above_foot = x[2] - p[2];  // c^z − p_c^z
    for (int i = 0; i < 3; ++i) xdot[i] = x[3 + i];
    for (int axis = 0; axis < 2; ++axis)  // (4.31), (4.32), corrected
      xdot[3 + axis] = (x[axis] * force_sum - moment[axis]) / (mass * height_above_foot);
    xdot[5] = force_sum / mass - gravity;  // (4.30), g > 0
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    r[0] = leg_length_residual(x, p, leg_length);  // leg length (4.35)
    for (int k = 0; k < 4; ++k) r[1 + k] = u[k] - p[np - nu + k];  // force rate (4.36)
    T xdot[nx];
    dynamics(x, u, p, xdot);
    slip.residual(x, xdot + 3, p, mass, gravity, leg_length, r + 5);  // (4.43)
  }

  // CoM above the foot at the nominal leg length, c − p − c0 with c0 = (0, 0, l0) (4.37); at
  // rest if the horizon ends standing.
  template <class T>
  void terminal_residual(const T* x, const T* p, T* r) const {
    com_above_foot_residual(x, p, leg_length, r);
    rest_residual(x, p[at_rest_parameter], r + 3);
  }

  template <class T>
  void path_constraints(const T* /*x*/, const T* /*u*/, const T* /*p*/, T* /*h*/) const {}

  ocp::Bounds<nx, nu, nh> bounds() const {
    ocp::Bounds<nx, nu, nh> b;
    b.u_lower.fill(0.0);  // (4.34): contact forces only push
    b.u_upper.fill(max_force_factor * mass * gravity);
    return b;
  }

  std::array<double, nr> stage_weights() const {
    return {leg_length_weight, force_rate_weight, force_rate_weight, force_rate_weight,
            force_rate_weight, slip.weight, slip.weight, slip.weight};
  }
  std::array<double, nr_terminal> terminal_weights() const {
    std::array<double, nr_terminal> w;
    w.fill(terminal_weight);
    return w;
  }

  /// Horizontal coordinate `axis` (0 = x, 1 = y) of corner k, for the foot centre in p.
  template <class T>
  T corner(const T* p, int k, int axis) const {
    const double half = 0.5 * (axis == 0 ? foot_length : foot_width);
    return p[axis] +
           kCornerSigns[static_cast<std::size_t>(k)][static_cast<std::size_t>(axis)] * half;
  }
};

static_assert(ocp::check_model<PointMass3d>());

}  // namespace stride::models
