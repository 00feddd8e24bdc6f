#pragma once
// The 3D point mass of §4.2 with the contact-force-edge parameterisation (4.9)–(4.11): the
// contact force at each corner k of a rectangular, axis-aligned foot is a non-negative
// combination of the edges of its linearised friction cone,
//
//   f_k = Σ_j α_kj e_j,   e_j = (s_j^x μ, s_j^y μ, 1),  s_j ∈ {(1, 1), (1, −1), (−1, −1), (−1, 1)},
//
// the four edges of the pyramid (4.45) inscribed in the cone (4.44): α ≥ 0 spans exactly the
// pyramid, so friction is respected by the bounds α ≥ 0 alone. The corners may stand at any
// height (the foot's height p_c^z is a parameter per stage: stairs, (4.23)).
// ContactForceEdgesModel<F> has F feet, each with its own centre and height — multi-contact at
// different heights, (4.23): a double support across a stair. A foot not in contact at a stage
// gets upper bounds 0 on its coefficients (Problem::set_control_bounds). The costs refer to
// foot 0 (the stance foot).
//
// ContactForceEdgesModel<F, 2> is the multi-particle model of §4.2.1 (issue 17): besides the
// waist particle c (the state, mass m − 2 m_l) two leg particles c_l of mass m_l each whose
// motion is known — the swing foot's path and the stance leg, positions and accelerations as
// stage parameters. (4.1)–(4.2) summed over the particles keep the dynamics explicit and the
// contact forces the controls (§4.2.4's conclusion for one particle carried over to several).
//
// Dynamics, the force balance (4.1) with g the positive magnitude (DESIGN.md):
//   m_w c̈ = Σ_k f_k − m_w g e_z − Σ_l m_l (c̈_l + g e_z)     (m_w = m without legs).
// The moment balance (4.2) about the origin, Σ_i c_i × m_i(c̈_i + g e_z) = Σ_k p_k × f_k (the
// ordering of (4.12); (4.2) prints the cross products with their factors swapped), is, with the
// force balance,
//   Σ_k (p_k − c) × f_k − Σ_l (c_l − c) × m_l (c̈_l + g e_z) = 0:
// about the waist particle the contact forces' torque is the leg particles' (none without legs).
// It is the path equality constraint h = 0 (3 rows); the solvers keep it.
// Costs (4.35)–(4.37): leg length, rate of the edge coefficients (the controls), the SLIP
// compliance term (4.43) (models/slip.hpp; off with β = 0) on the total contact force per unit
// mass, terminal waist particle above the foot at the nominal leg length.
#include <array>
#include <string_view>

#include <stride/models/leg_costs.hpp>
#include <stride/models/slip.hpp>
#include <stride/ocp/model.hpp>

namespace stride::models {

template <int Feet, int Legs = 0>
struct ContactForceEdgesModel {
  static_assert(Feet == 1 || Feet == 2, "name: one or two feet");
  static_assert(Legs == 0 || Legs == 2, "no leg particles, or one per leg");
  static constexpr std::string_view name = Legs == 0 ? (Feet == 1 ? "contact_force_edges" : "contact_force_edges_2")
                                                     : (Feet == 1 ? "multi_particle" : "multi_particle_2");
  static constexpr int kFeet = Feet, kLegs = Legs, kCornersPerFoot = 4, kCorners = kCornersPerFoot * Feet, kEdges = 4;
  // x = (c, ċ) [6], the waist particle (the CoM without legs); u = α_kj, corner k major (foot
  // 0's four corners first) [16 F]; p = (foot_0 centre (x, y, z = p_c^z), …, foot_{F−1} centre,
  // at_rest, leg particles (c_l [3], c̈_l [3]) per leg [6 Legs], u_prev [16 F]): the feet, whether
  // the horizon ends standing (terminal stage only, models/leg_costs.hpp), the legs' known motion
  // and the previous sample's coefficients for the rate term.
  static constexpr int nx = 6, nu = kCorners * kEdges, np = 3 * Feet + 1 + 6 * Legs + nu;
  static constexpr int at_rest_parameter = 3 * Feet;
  static constexpr int leg_parameter = 3 * Feet + 1;  // leg l's c_l at leg_parameter + 6 l, c̈_l 3 later
  // r = (‖c − p_foot0‖ − l0, u − u_prev [16 F], SLIP (4.43) [3]); terminal r = (c − p_foot0 −
  // (0, 0, l0) [3], at_rest · ċ [3]).
  static constexpr int nr = 1 + nu + 3, nr_terminal = 6;
  static constexpr int nh = 3;  // Σ_k (p_k − c) × f_k = 0

  double mass = 50.0;         // m [kg], §4.3.1: all particles together
  double leg_mass = Legs == 0 ? 0.0 : 0.15 * 50.0;  // m_l [kg] per leg particle (HRP-2: legs 30 %, §3.6.2)
  double gravity = 9.81;      // g [m/s²], positive magnitude
  double leg_length = 1.0;    // l0 [m]
  double foot_length = 0.20;  // along x [m]
  double foot_width = 0.10;   // along y [m]
  double friction = 0.5;      // μ of (4.44)
  // 0 ≤ α_kj ≤ max_force_factor · m g / kEdges: a corner's normal force Σ_j α_kj stays below
  // max_force_factor · m g ((4.41); u_max open in the thesis, as in PointMass3d).
  double max_force_factor = 2.0;
  double leg_length_weight = 1.0;   // (4.35)
  double force_rate_weight = 1e-8;  // α, (4.36)
  double terminal_weight = 1e3;     // γ, (4.37)
  SlipTerm slip;                    // k, β and the target of (4.43)

  /// Corner k's offset from its foot's centre in units of the half sizes (as PointMass3d's),
  /// for k mod 4.
  static constexpr std::array<std::array<double, 2>, kCornersPerFoot> kCornerSigns = {
      {{1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0}, {-1.0, 1.0}}};
  /// The signs (s^x, s^y) of edge j's tangential part.
  static constexpr std::array<std::array<double, 2>, kEdges> kEdgeSigns = {
      {{1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0}, {-1.0, 1.0}}};

  /// The force f_k [3] of corner k from the coefficients u (4.9).
  template <class T>
  void corner_force(const T* u, int k, T* f) const {
    const T* a = u + kEdges * k;
    T tangential[2] = {T(0.0), T(0.0)};
    T normal = a[0];
    for (int j = 0; j < kEdges; ++j) {
      if (j > 0) normal = normal + a[j];
      for (int axis = 0; axis < 2; ++axis)
        tangential[axis] = tangential[axis] + (friction * kEdgeSigns[static_cast<std::size_t>(j)][static_cast<std::size_t>(axis)]) * a[j];
    }
    f[0] = tangential[0];
    f[1] = tangential[1];
    f[2] = normal;
  }

  /// Coordinate `axis` (0 x, 1 y, 2 z) of corner k (of foot k / 4) for the feet in p.
  template <class T>
  T corner(const T* p, int k, int axis) const {
    const T* foot = p + 3 * (k / kCornersPerFoot);
    if (axis == 2) return foot[2];
    const double half = 0.5 * (axis == 0 ? foot_length : foot_width);
    return foot[axis] +
           kCornerSigns[static_cast<std::size_t>(k % kCornersPerFoot)][static_cast<std::size_t>(axis)] * half;
  }

  double waist_mass() const { return mass - Legs * leg_mass; }

  /// Σ_k f_k [3].
  template <class T>
  void total_force(const T* u, T* total) const {
    total[0] = total[1] = total[2] = T(0.0);
    for (int k = 0; k < kCorners; ++k) {
      T f[3];
      corner_force(u, k, f);
      for (int i = 0; i < 3; ++i) total[i] = total[i] + f[i];
    }
  }

  /// Leg particle l's weight-and-inertia force m_l (c̈_l + g e_z) [3] (a constant of the stage).
  template <class T>
  void leg_load(const T* p, int l, T* load) const {
    const T* a = p + leg_parameter + 6 * l + 3;
    for (int i = 0; i < 3; ++i) load[i] = leg_mass * (i == 2 ? a[i] + gravity : a[i]);
  }

  template <class T>
  void dynamics(const T* x, const T* u, const T* p, T* xdot) const {
    T total[3];
    total_force(u, total);
    for (int l = 0; l < Legs; ++l) {
      T load[3];
      leg_load(p, l, load);
      for (int i = 0; i < 3; ++i) total[i] = total[i] - load[i];
    }
    for (int i = 0; i < 3; ++i) xdot[i] = x[3 + i];
    const double m_w = waist_mass();
    xdot[3] = total[0] / m_w;  // (4.1)
    xdot[4] = total[1] / m_w;
    xdot[5] = total[2] / m_w - gravity;
  }

  // Σ_k (p_k − c) × f_k − Σ_l (c_l − c) × m_l (c̈_l + g e_z): zero by the moment balance (4.2), (4.12).
  template <class T>
  void path_constraints(const T* x, const T* u, const T* p, T* h) const {
    h[0] = h[1] = h[2] = T(0.0);
    const auto add_torque = [&](const T* r, const T* f, double sign) {
      h[0] = h[0] + sign * (r[1] * f[2] - r[2] * f[1]);
      h[1] = h[1] + sign * (r[2] * f[0] - r[0] * f[2]);
      h[2] = h[2] + sign * (r[0] * f[1] - r[1] * f[0]);
    };
    for (int k = 0; k < kCorners; ++k) {
      T f[3];
      corner_force(u, k, f);
      const T r[3] = {corner(p, k, 0) - x[0], corner(p, k, 1) - x[1], corner(p, k, 2) - x[2]};
      add_torque(r, f, 1.0);
    }
    for (int l = 0; l < Legs; ++l) {
      T load[3];
      leg_load(p, l, load);
      const T* c = p + leg_parameter + 6 * l;
      const T r[3] = {c[0] - x[0], c[1] - x[1], c[2] - x[2]};
      add_torque(r, load, -1.0);
    }
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    r[0] = leg_length_residual(x, p, leg_length);  // (4.35)
    for (int i = 0; i < nu; ++i) r[1 + i] = u[i] - p[np - nu + i];  // (4.36)
    // (4.43) on the ground reaction: Σf/m − g e_z, the waist particle's c̈ without legs.
    T acceleration[3];
    total_force(u, acceleration);
    for (int i = 0; i < 3; ++i) acceleration[i] = acceleration[i] / mass - (i == 2 ? gravity : 0.0);
    slip.residual(x, acceleration, p, mass, gravity, leg_length, r + 1 + nu);
  }

  template <class T>
  void terminal_residual(const T* x, const T* p, T* r) const {  // (4.37), at rest standing
    com_above_foot_residual(x, p, leg_length, r);
    rest_residual(x, p[at_rest_parameter], r + 3);
  }

  ocp::Bounds<nx, nu, nh> bounds() const {
    ocp::Bounds<nx, nu, nh> b;
    b.u_lower.fill(0.0);  // α ≥ 0: inside the friction pyramid
    b.u_upper.fill(max_force_factor * mass * gravity / kEdges);
    b.h_lower.fill(0.0);  // the moment balance, an equality
    b.h_upper.fill(0.0);
    return b;
  }

  std::array<double, nr> stage_weights() const {
    std::array<double, nr> w;
    w.fill(force_rate_weight);
    w[0] = leg_length_weight;
    for (int i = 1 + nu; i < nr; ++i) w[static_cast<std::size_t>(i)] = slip.weight;
    return w;
  }
  std::array<double, nr_terminal> terminal_weights() const {
    std::array<double, nr_terminal> w;
    w.fill(terminal_weight);
    return w;
  }
};

/// One foot: the model of §4.2 and the stairs scenarios.
using ContactForceEdges = ContactForceEdgesModel<1>;
/// Two feet, each at its own height: double support (on stairs).
using ContactForceEdges2 = ContactForceEdgesModel<2>;

/// The multi-particle model of §4.2.1: waist and two leg particles, one foot or two.
using MultiParticle = ContactForceEdgesModel<1, 2>;
using MultiParticle2 = ContactForceEdgesModel<2, 2>;

static_assert(ocp::check_model<ContactForceEdges>());
static_assert(ocp::check_model<ContactForceEdges2>());
static_assert(ocp::check_model<MultiParticle>());
static_assert(ocp::check_model<MultiParticle2>());

}  // namespace stride::models
