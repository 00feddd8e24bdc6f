#pragma once
// The linear walking MPC of chapter 2 as an ordinary OCP (DESIGN.md, "Free foot placement as
// an ordinary OCP"): the jerk-controlled LIPM of appendix A with the support-foot position as
// a state, f_{k+1} = f_k + Δf_k, so that the previewed foot positions P̄ of (2.53) are the
// step displacements Δf_k — controls bounded to zero except at step transitions (the
// condenser eliminates them, leaving exactly the variables of (2.53)).
//
//   x = (c^x, ċ^x, c̈^x, c^y, ċ^y, c̈^y, f^x, f^y)    u = (jerk^x, jerk^y, Δf^x, Δf^y)
//
// Every cost and constraint of stage k is written on the next state x_{k+1} = Ā x_k + B̄ u_k
// (2.36), so that the N stages cover the rows i+1 … i+N of (2.40)–(2.42) exactly and nothing
// constrains the measured x_0. Sign convention as in jerk_point_mass.hpp: g > 0 and
// z = c − (h/g) c̈.
//
// Stage parameters p (np = 20):
//   p0, p1  velocity reference ċ_ref in the world frame (2.26)
//   p2, p3  cos, sin of the yaw of the support foot at k+1: the CoP constraint's frame (2.57)
//   p4, p5  cos, sin of the yaw of the support foot at k: the frame of the step Δf_k (2.62)
//   p6, p7  the CoM height c^z and its acceleration c̈^z at k+1, read only with varying_height:
//           the cart-table relation (3.1), z = c − c^z/(c̈^z + g) c̈, linear time-varying
//           in (x, u) for a predefined c^z(t) (§3.1; (3.1) printed with g < 0)
//   p8, p9  c^z and c̈^z at k (the CoP z_k of the toe rows), read only with varying_height
//   p10     λ, the legs' share of the vertical force at k+1 (appendix C, 0 for one mass)
//   p11,p12 σ, the legs' CoP terms at k+1 that the QP's variables do not carry (world frame)
//   p13..15 λ, σ at k (the CoP z_k of the toe rows)
//   p16..   per CoM face j: the secant's widening Δb_j / z⁺_max of (3.17) (lift-off rows; 0 without toes)
//
// The three-mass CoP (3.34) with a waist particle (the state's c) and two leg particles that
// follow the feet (walking/walking_mpc.hpp) is, relative to the support foot,
//   z − f = (1 − λ)(z_w − f) + σ + Σⱼ κⱼ Δfⱼ,
// z_w the waist's own CoP (3.1), 1 − λ = m_w (c̈_w^z + g) / Σ_k m_k (c̈_k^z + g). The last sum
// is the swing leg's quintic, linear in the previewed landings (3.49): it reads steps Δfⱼ of
// other stages, which a stage's constraint cannot, so the controller adds it to the dense QP
// (Condenser::add_path_control_terms) and to σ where the step is known. The toe rows' z_k is
// the same CoP at k (p13..15). λ = σ = 0 is the one point mass of chapter 2.
//
// The CoM rows (§3.2, figure 3.1) are written for a stage whose step Δf_k lands a foot: sample k
// is the touchdown (the double support begins, ⁻DS), sample k + 1 the lift-off of the rear foot
// (it ends, DS⁺; the double support is one sample, §2.5.1). With the faces nⱼ of the reachable
// polygons (robot/reachable_set.hpp), the controller bounding each row by its polygon's bⱼ:
//   touchdown rows (3.9): nⱼ · R(θ_{k+1})ᵀ (c − f_{k+1}), the CoM against the landing foot;
//   lift-off rows (3.8):  nⱼ · R(θ_k)ᵀ (c − f_k), the CoM against the foot lifting off, with toes
//                         (3.17) minus (Δb_j / z⁺_max) · R(θ_k)ᵀ (z_k − f_k) along the foot: the
//                         polygon grows linearly from the flat foot's to the one on the toe as
//                         the rear foot's last CoP z_k passes its toe joint (3.12).
// Each at two instants: the touchdown rows with c_k and c_{k−1}, the lift-off ones with c_{k+1}
// and c_{k+2}. Not in the thesis, which takes the double support's ends as the extremes: the
// swing foot's quintic (closed_loop.hpp) has covered 98 % of its step one sample before touchdown
// and 2 % one sample after lift-off, while the CoM is a whole sample farther from that foot, so
// those samples stretch the legs more (measured: a 0.6 m/s walk at 0.80 m had one unrealisable
// sample at each). c_{k−1} and c_{k+2} come from x_k and x_{k+1} by the cubic of constant jerk
// without its jerk term (T³/6 · jerk, under 2 mm here: the polygons' grid shrink is 2 mm).
// The foot-placement rows come twice, for a right foot placed relative to a left support and
// mirrored (y → −y) for a left foot; the controller's bounds enable one set at a step. So the
// constraint matrices do not alternate with the feet, and for straight walking every matrix
// of the QP is the same at every sample (the condenser then only recomputes vectors).
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string_view>

#include <Eigen/Core>

#include <stride/ocp/model.hpp>

namespace stride::models {

struct LipmWalking {
  static constexpr std::string_view name = "lipm_walking";
  static constexpr int max_com_faces = 10;  // faces of the CoM polygons (3.4)
  static constexpr int nx = 8, nu = 4, np = 16 + max_com_faces;
  // r = (ċ_{k+1} − ċ_ref [2], jerk_k [2], z_{k+1} − f_{k+1} [2]): (2.26), (2.27), (2.28).
  static constexpr int nr = 6, nr_terminal = 0;
  static constexpr int max_polygon_edges = 8;
  // h = (CoP in the support frame [2] (2.57), capture point in the support frame [2], foot
  // placement rows of a right foot [max_polygon_edges] and of a left foot [max_polygon_edges]
  // (2.62), then the CoM rows: touchdown (3.9) and lift-off (3.8), (3.17) [max_com_faces each, at
  // two instants]).
  static constexpr int nh = 4 + 2 * max_polygon_edges + 4 * max_com_faces;
  /// The CoM rows' first rows; instant 0: c_k (touchdown) or c_{k+1} (lift-off), instant 1: c_{k−1}
  /// or c_{k+2}.
  static constexpr int touchdown_row(int instant) { return 4 + 2 * max_polygon_edges + instant * max_com_faces; }
  static constexpr int liftoff_row(int instant) { return touchdown_row(2) + instant * max_com_faces; }
  static constexpr int leg_parameter = 10;      // λ, then σ^x, σ^y at k + 1
  static constexpr int leg_now_parameter = 13;  // the same at k
  static constexpr int toe_parameter = 16;
  /// The first of the two capture-point rows: ξ = c + ċ/ω, ω = √(g/h), of x_{k+1} relative to
  /// f_{k+1} in that support's frame. Not in the thesis: the controller bounds it at the last
  /// stage of a preview that ends standing, so that the robot comes to rest where its CoP can
  /// still hold it (walking/walking_mpc.cpp).
  static constexpr int capture_row = 2;
  /// The first row of the foot-placement rows of a right (or left) foot.
  static constexpr int placement_row(bool right_foot) {
    return right_foot ? 4 : 4 + max_polygon_edges;
  }
  static constexpr bool linear_time_invariant = true;

  double com_height = 0.814;  // h [m], the constant height of chapter 2
  double gravity = 9.81;      // g [m/s²]
  // Chapter 3 (§3.1): the height varies with time, given per stage by p6, p7 (LTV); otherwise
  // the constant com_height, chapter 2's LTI model (p6, p7 ignored).
  bool varying_height = false;
  double sample_time = 0.1;   // T [s]: ḟ = Δf / T makes the exact discretisation f + Δf
  // Weights of ½ Σ w r², objective (2.47).
  double velocity_weight = 1.0;  // (2.26)
  double jerk_weight = 1e-6;     // α (2.27)
  double cop_weight = 1e-6;      // β (2.28)
  // Foot-placement polygon of a right foot relative to its left support, in the support frame:
  // rows normal · d ≤ offset; unused rows have a zero normal (their bounds are left infinite).
  std::array<std::array<double, 2>, max_polygon_edges> polygon_normals{};
  std::array<double, max_polygon_edges> polygon_offsets{};
  int polygon_edges = 0;
  // The faces of the CoM polygons (3.4), shared by every band, side and toe angle; unused faces
  // are zero (their rows' bounds stay infinite).
  std::array<std::array<double, 2>, max_com_faces> com_normals{};

  LipmWalking() {
    set_polygon(std::array<Eigen::Vector2d, 5>{
        Eigen::Vector2d(-0.28, -0.2), {-0.2, -0.3}, {0.0, -0.4}, {0.2, -0.3}, {0.28, -0.2}});
  }

  /// The half-planes of a convex polygon listed counter-clockwise (edge j from v_j to v_{j+1}).
  template <class Vertices>
  void set_polygon(const Vertices& vertices) {
    const int n = static_cast<int>(std::size(vertices));
    if (n < 3 || n > max_polygon_edges)
      throw std::invalid_argument("LipmWalking: the foot polygon needs 3 to 8 vertices");
    polygon_normals = {};
    polygon_offsets = {};
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d& a = vertices[static_cast<std::size_t>(j)];
      const Eigen::Vector2d& b = vertices[static_cast<std::size_t>((j + 1) % n)];
      const Eigen::Vector2d outward = Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized();
      polygon_normals[static_cast<std::size_t>(j)] = {outward.x(), outward.y()};
      polygon_offsets[static_cast<std::size_t>(j)] = outward.dot(a);
    }
    polygon_edges = n;
  }

  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    for (int axis = 0; axis < 2; ++axis) {  // triple integrator, the continuous form of (2.36)
      const int i = 3 * axis;
      xdot[i] = x[i + 1];
      xdot[i + 1] = x[i + 2];
      xdot[i + 2] = u[axis];
    }
    xdot[6] = u[2] * (1.0 / sample_time);  // f_{k+1} = f_k + Δf_k over one sample
    xdot[7] = u[3] * (1.0 / sample_time);
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    for (int axis = 0; axis < 2; ++axis) {
      const Next<T> next = next_axis(x + 3 * axis, u[axis], p);
      r[axis] = next.velocity - p[axis];                     // (2.26)
      r[2 + axis] = u[axis];                                 // (2.27)
      r[4 + axis] = cop_offset(next, x[6 + axis] + u[2 + axis], p, axis);  // (2.28)
    }
  }

  template <class T>
  void terminal_residual(const T* /*x*/, const T* /*p*/, T* /*r*/) const {}

  template <class T>
  void path_constraints(const T* x, const T* u, const T* p, T* h) const {
    const Next<T> next_x = next_axis(x, u[0], p), next_y = next_axis(x + 3, u[1], p);
    const T foot_x = x[6] + u[2], foot_y = x[7] + u[3];  // f_{k+1}
    // CoP of x_{k+1} relative to f_{k+1}, in the frame of that support foot (2.57).
    const T dx = cop_offset(next_x, foot_x, p, 0), dy = cop_offset(next_y, foot_y, p, 1);
    h[0] = p[2] * dx + p[3] * dy;
    h[1] = p[2] * dy - p[3] * dx;
    // Its capture point, in the same frame: with the CoP held at ξ the LIPM comes to rest
    // above it (ξ̇ = ω (ξ − z), the unstable mode of (2.39)).
    const T inverse_omega = sqrt(height_over_gravity(p));  // 1/ω, ω = √((g + c̈^z)/c^z)
    const T xi_x = next_x.position + inverse_omega * next_x.velocity - foot_x;
    const T xi_y = next_y.position + inverse_omega * next_y.velocity - foot_y;
    h[capture_row] = p[2] * xi_x + p[3] * xi_y;
    h[capture_row + 1] = p[2] * xi_y - p[3] * xi_x;
    // The step Δf_k in the frame of the support foot f_k, against the polygon (2.62).
    const T sx = p[4] * u[2] + p[5] * u[3];
    const T sy = p[4] * u[3] - p[5] * u[2];
    for (int j = 0; j < max_polygon_edges; ++j) {
      const auto& n = polygon_normals[static_cast<std::size_t>(j)];
      h[placement_row(true) + j] = n[0] * sx + n[1] * sy;
      h[placement_row(false) + j] = n[0] * sx - n[1] * sy;
    }
    // The CoM rows of §3.2–3.3 (see the head of this file).
    const double t = sample_time, t2 = t * t / 2;
    const T com_x[4] = {x[0], x[0] - t * x[1] + t2 * x[2],  // c_k, c_{k−1}, c_{k+1}, c_{k+2}
                        next_x.position, next_x.position + t * next_x.velocity + t2 * next_x.acceleration};
    const T com_y[4] = {x[3], x[3] - t * x[4] + t2 * x[5], next_y.position,
                        next_y.position + t * next_y.velocity + t2 * next_y.acceleration};
    const T hog = height_over_gravity_now(p);  // z_k − f_k, along the rear foot
    const T share = 1.0 - p[leg_now_parameter];
    const T cop_x = share * (x[0] - hog * x[2] - x[6]) + p[leg_now_parameter + 1];
    const T cop_y = share * (x[3] - hog * x[5] - x[7]) + p[leg_now_parameter + 2];
    const T cop_along = p[4] * cop_x + p[5] * cop_y;
    for (int instant = 0; instant < 2; ++instant) {
      const T ex = com_x[instant] - foot_x, ey = com_y[instant] - foot_y;  // c − f_{k+1}
      const T land_x = p[2] * ex + p[3] * ey, land_y = p[2] * ey - p[3] * ex;
      const T lx = com_x[2 + instant] - x[6], ly = com_y[2 + instant] - x[7];  // c − f_k
      const T rear_x = p[4] * lx + p[5] * ly, rear_y = p[4] * ly - p[5] * lx;
      for (int j = 0; j < max_com_faces; ++j) {
        const auto& n = com_normals[static_cast<std::size_t>(j)];
        h[touchdown_row(instant) + j] = n[0] * land_x + n[1] * land_y;  // (3.9)
        h[liftoff_row(instant) + j] =
            n[0] * rear_x + n[1] * rear_y - p[toe_parameter + j] * cop_along;  // (3.8), (3.17)
      }
    }
  }

  ocp::Bounds<nx, nu, nh> bounds() const {
    return {};  // infinite; the walking controller sets them per stage from its gait schedule
  }

  std::array<double, nr> stage_weights() const {
    return {velocity_weight, velocity_weight, jerk_weight, jerk_weight, cop_weight, cop_weight};
  }
  std::array<double, nr_terminal> terminal_weights() const { return {}; }

  /// c^z/(c̈^z + g) at k+1, (3.1): the stage's parameters, or chapter 2's constant h/g.
  template <class T>
  T height_over_gravity(const T* p) const {
    return varying_height ? T(p[6] / (gravity + p[7])) : T(com_height / gravity);
  }

  /// The same at k (p8, p9).
  template <class T>
  T height_over_gravity_now(const T* p) const {
    return varying_height ? T(p[8] / (gravity + p[9])) : T(com_height / gravity);
  }

  // One axis of x_{k+1} = Ā x_k + B̄ jerk_k (2.36), (2.38), and its CoP z = c − c^z/(c̈^z + g) c̈
  // (3.1; chapter 2: c − (h/g) c̈).
  template <class T>
  struct Next {
    T position, velocity, acceleration, cop;
  };
  template <class T>
  Next<T> next_axis(const T* axis, const T& jerk, const T* p) const {
    const double t = sample_time;
    Next<T> n;
    n.position = axis[0] + t * axis[1] + (t * t / 2) * axis[2] + (t * t * t / 6) * jerk;
    n.velocity = axis[1] + t * axis[2] + (t * t / 2) * jerk;
    n.acceleration = axis[2] + t * jerk;
    n.cop = n.position - height_over_gravity(p) * n.acceleration;
    return n;
  }

  // z_{k+1} − f_{k+1} along one axis: the one mass's (2.28), or with leg particles the three
  // masses' (3.34) without the terms in other stages' steps (see the head of this file).
  template <class T, class Foot>
  T cop_offset(const Next<T>& next, const Foot& foot, const T* p, int axis) const {
    return (1.0 - p[leg_parameter]) * (next.cop - foot) + p[leg_parameter + 1 + axis];
  }
};

static_assert(ocp::check_model<LipmWalking>());

}  // namespace stride::models
