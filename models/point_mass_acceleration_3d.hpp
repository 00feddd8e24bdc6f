#pragma once
// The 3D point mass of appendix D (§4.4), "feasibility by inequality constraints": the controls
// are the CoM acceleration c̈, and dynamic feasibility is a set of path inequalities instead of
// bounds, (4.46)–(4.49) — the alternative to the contact-force parameterisations of
// models/point_mass_3d.hpp and models/contact_force_edges.hpp.
//
// Derivation (g > 0, DESIGN.md). With f̃_k = f_k / m the contact forces per unit mass at the
// corners p_k of a rectangular, axis-aligned foot (height p_c^z), the Newton–Euler equations
// (4.1), (4.2), (4.12) are W f̃ = C, (4.47):
//   Σ_k f̃_k = c̈ + g e_z,   Σ_k (p_k − c) × f̃_k = 0,
// i.e. (4.48) with the moments taken about the CoM instead of the origin (the same equations
// given the force balance). (4.48) as printed has the z-moment row (P_y, P_x, 0); the cross
// product's z component is p^x f^y − p^y f^x, so it is (−P_y, P_x, 0).
// The contact forces are the minimum-norm distribution f̃ = W⁺ C = Wᵀ (W Wᵀ)⁻¹ C (W has full
// row rank 6 for the four corners), and (4.49) asks each f_k to lie in the friction pyramid
// (4.45): A' f_k ≥ 0, five rows per corner, h = A W⁺ C ≥ 0 (per unit mass, m/s²: (4.49)
// multiplied by m is the same condition). This is sufficient, not
// necessary: another distribution may be feasible where the minimum-norm one is not — the price
// of not having the forces as controls.
// Costs as in PointMass3d: leg length (4.35), rate of the total force (4.36) — the residual is
// c̈ − c̈_prev with the weight α m², i.e. ½ α (m Δc̈)² —, the SLIP term (4.43) on c̈, terminal CoM
// above the foot (4.37).
#include <array>
#include <string_view>

#include <stride/models/leg_costs.hpp>
#include <stride/models/slip.hpp>
#include <stride/ocp/scalar_math.hpp>
#include <stride/ocp/model.hpp>

namespace stride::models {

struct PointMassAcceleration3d {
  static constexpr std::string_view name = "point_mass_acceleration_3d";
  static constexpr int kCorners = 4, kRowsPerCorner = 5;
  // x = (c, ċ); u = c̈ [3]; p = (foot^x, foot^y, foot^z = p_c^z, at_rest, u_prev [3]), at_rest
  // as in PointMass3d.
  static constexpr int nx = 6, nu = 3, np = 7;
  static constexpr int at_rest_parameter = 3;
  // r = (‖c − p_foot‖ − l0, u − u_prev [3], SLIP (4.43) [3]); terminal (c − p_foot − (0, 0, l0),
  // at_rest · ċ).
  static constexpr int nr = 7, nr_terminal = 6;
  static constexpr int nh = kCorners * kRowsPerCorner;  // (4.49)

  double mass = 50.0;
  double gravity = 9.81;
  double leg_length = 1.0;
  double foot_length = 0.20;
  double foot_width = 0.10;
  double friction = 0.5;  // μ of (4.45)
  double leg_length_weight = 1.0;
  double force_rate_weight = 1e-8;
  double terminal_weight = 1e3;
  SlipTerm slip;

  static constexpr std::array<std::array<double, 2>, kCorners> kCornerSigns = {
      {{1.0, 1.0}, {1.0, -1.0}, {-1.0, -1.0}, {-1.0, 1.0}}};

  template <class T>
  T corner(const T* p, int k, int axis) const {
    if (axis == 2) return p[2];
    const double half = 0.5 * (axis == 0 ? foot_length : foot_width);
    return p[axis] + kCornerSigns[static_cast<std::size_t>(k)][static_cast<std::size_t>(axis)] * half;
  }

  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    for (int i = 0; i < 3; ++i) {
      xdot[i] = x[3 + i];
      xdot[3 + i] = u[i];
    }
  }

  /// The minimum-norm contact forces per unit mass f̃ = W⁺ C [3 × kCorners, corner major].
  template <class T>
  void minimum_norm_forces(const T* x, const T* u, const T* p, T* f) const {
    // Column block k of W: (I; [r_k]×) with r_k = p_k − c, so that W f̃ = (Σ f̃_k, Σ r_k × f̃_k).
    T r[kCorners][3];
    for (int k = 0; k < kCorners; ++k)
      for (int i = 0; i < 3; ++i) r[k][i] = corner(p, k, i) - x[i];
    T W[6][3 * kCorners];
    for (int k = 0; k < kCorners; ++k) {
      const T zero(0.0), one(1.0);
      const T block[6][3] = {{one, zero, zero},         {zero, one, zero},         {zero, zero, one},
                             {zero, -r[k][2], r[k][1]}, {r[k][2], zero, -r[k][0]}, {-r[k][1], r[k][0], zero}};
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 3; ++j) W[i][3 * k + j] = block[i][j];
    }
    // M = W Wᵀ (symmetric positive definite), its Cholesky factor L, then y = M⁻¹ C.
    T L[6][6];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j <= i; ++j) {
        T s = W[i][0] * W[j][0];
        for (int c = 1; c < 3 * kCorners; ++c) s = s + W[i][c] * W[j][c];
        for (int c = 0; c < j; ++c) s = s - L[i][c] * L[j][c];
        L[i][j] = i == j ? sqrt(s) : s / L[j][j];
      }
    const T C[6] = {u[0], u[1], u[2] + gravity, T(0.0), T(0.0), T(0.0)};  // (4.48), about the CoM
    T y[6];
    for (int i = 0; i < 6; ++i) {  // L z = C
      T s = C[i];
      for (int c = 0; c < i; ++c) s = s - L[i][c] * y[c];
      y[i] = s / L[i][i];
    }
    for (int i = 5; i >= 0; --i) {  // Lᵀ y = z
      T s = y[i];
      for (int c = i + 1; c < 6; ++c) s = s - L[c][i] * y[c];
      y[i] = s / L[i][i];
    }
    for (int c = 0; c < 3 * kCorners; ++c) {  // f̃ = Wᵀ y
      T s = W[0][c] * y[0];
      for (int i = 1; i < 6; ++i) s = s + W[i][c] * y[i];
      f[c] = s;
    }
  }

  // h = A W⁺ C ≥ 0 (4.49): per corner f̃^x + μ f̃^z, −f̃^x + μ f̃^z, f̃^y + μ f̃^z, −f̃^y + μ f̃^z, f̃^z.
  template <class T>
  void path_constraints(const T* x, const T* u, const T* p, T* h) const {
    T f[3 * kCorners];
    minimum_norm_forces(x, u, p, f);
    for (int k = 0; k < kCorners; ++k) {
      const T fx = f[3 * k], fy = f[3 * k + 1], fz = f[3 * k + 2];
      T* row = h + kRowsPerCorner * k;
      row[0] = fx + friction * fz;  // (4.45)
      row[1] = friction * fz - fx;
      row[2] = fy + friction * fz;
      row[3] = friction * fz - fy;
      row[4] = fz;
    }
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    r[0] = leg_length_residual(x, p, leg_length);  // (4.35)
    for (int i = 0; i < 3; ++i) r[1 + i] = u[i] - p[np - nu + i];           // (4.36), weight α m²
    slip.residual(x, u, p, mass, gravity, leg_length, r + 4);               // (4.43)
  }

  template <class T>
  void terminal_residual(const T* x, const T* p, T* r) const {  // (4.37), at rest standing
    com_above_foot_residual(x, p, leg_length, r);
    rest_residual(x, p[at_rest_parameter], r + 3);
  }

  ocp::Bounds<nx, nu, nh> bounds() const {
    ocp::Bounds<nx, nu, nh> b;
    b.h_lower.fill(0.0);  // (4.49); h_upper stays +inf
    return b;
  }

  std::array<double, nr> stage_weights() const {
    const double rate = force_rate_weight * mass * mass;  // ½ α (m Δc̈)²
    return {leg_length_weight, rate, rate, rate, slip.weight, slip.weight, slip.weight};
  }
  std::array<double, nr_terminal> terminal_weights() const {
    std::array<double, nr_terminal> w;
    w.fill(terminal_weight);
    return w;
  }
};

static_assert(ocp::check_model<PointMassAcceleration3d>());

}  // namespace stride::models
