#pragma once
// The hanging-chain benchmark of acados (examples/c/chain_model), as specified in
// /work/shared/data/chain_acados.json: NMF point masses joined by springs to a fixed point at
// the origin, the last point's acceleration being the control. Not from the thesis: a scalable
// nonlinear model (nx = 6 NMF) for solver and code-generation tests.
//
// Spring i links p_{i−1} and p_i (p_0 = origin, i = 1..NMF); with d_i = p_i − p_{i−1},
// its force on p_i is −F_i with F_i = D (1 − L/‖d_i‖) d_i, and +F_i on p_{i−1}. Point i < NMF:
// v̇_i = (F_{i+1} − F_i)/m − g e_z; the actuated last point: v̇_NMF = u.
#include <array>
#include <string_view>

#include <stride/ocp/model.hpp>

namespace stride::models {

namespace detail {
inline constexpr std::array<std::string_view, 8> kHangingChainNames = {
    "hanging_chain_1", "hanging_chain_2", "hanging_chain_3", "hanging_chain_4",
    "hanging_chain_5", "hanging_chain_6", "hanging_chain_7", "hanging_chain_8"};
}  // namespace detail

template <int NMF>
struct HangingChain {
  static_assert(NMF >= 1 && NMF <= 8, "HangingChain: NMF (number of free masses) is 1..8");

  static constexpr std::string_view name = detail::kHangingChainNames[NMF - 1];
  static constexpr int num_masses = NMF;
  // x = (p_1, v_1, …, p_NMF, v_NMF), 6 per point; u = v̇_NMF [3]; p = x_ref [nx].
  static constexpr int nx = 6 * NMF, nu = 3, np = nx;
  // r = (x − x_ref [nx], u [3]); terminal r = x − x_ref [nx].
  static constexpr int nr = nx + 3, nr_terminal = nx;
  static constexpr int nh = 0;

  double mass = 0.03;             // m [kg] of each point
  double spring_stiffness = 1.0;  // D [N/m]
  double rest_length = 0.033;     // L [m]
  double gravity = 9.81;          // g [m/s²], positive magnitude, along −z
  double max_control = 10.0;      // |u_j| <= max_control [m/s²]
  // The wall y >= wall_y on every point. The OCP relaxes it at stages 0 and N (the benchmark
  // enforces it at stages 1..N−1 only: x0 may violate it).
  double wall_y = -0.01;
  // Weights of ½ Σ w r² (the json's cost, not scaled by the sample time).
  double state_weight = 0.01;
  double control_weight = 1.0;

  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    // spring[i] = F_{i+1} (0-based: the spring ending at point i), i = 0..NMF−1.
    std::array<std::array<T, 3>, NMF> spring;
    for (int i = 0; i < NMF; ++i) {
      const T* pos = x + 6 * i;
      T d[3];
      for (int j = 0; j < 3; ++j) d[j] = i == 0 ? pos[j] : pos[j] - x[6 * (i - 1) + j];
      const T length = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const T scale = spring_stiffness * (1.0 - rest_length / length);
      for (int j = 0; j < 3; ++j) spring[i][j] = scale * d[j];
    }
    for (int i = 0; i < NMF; ++i) {
      const T* vel = x + 6 * i + 3;
      T* pos_dot = xdot + 6 * i;
      T* vel_dot = xdot + 6 * i + 3;
      for (int j = 0; j < 3; ++j) pos_dot[j] = vel[j];
      if (i == NMF - 1) {
        for (int j = 0; j < 3; ++j) vel_dot[j] = u[j];  // the actuated end
      } else {
        for (int j = 0; j < 3; ++j) vel_dot[j] = (spring[i + 1][j] - spring[i][j]) / mass;
        vel_dot[2] = vel_dot[2] - gravity;
      }
    }
  }

  template <class T>
  void stage_residual(const T* x, const T* u, const T* p, T* r) const {
    for (int i = 0; i < nx; ++i) r[i] = x[i] - p[i];
    for (int j = 0; j < 3; ++j) r[nx + j] = u[j];
  }

  template <class T>
  void terminal_residual(const T* x, const T* p, T* r) const {
    for (int i = 0; i < nx; ++i) r[i] = x[i] - p[i];
  }

  template <class T>
  void path_constraints(const T* /*x*/, const T* /*u*/, const T* /*p*/, T* /*h*/) const {}

  ocp::Bounds<nx, nu, nh> bounds() const {
    ocp::Bounds<nx, nu, nh> b;
    b.u_lower.fill(-max_control);
    b.u_upper.fill(max_control);
    for (int i = 0; i < NMF; ++i) b.x_lower[static_cast<std::size_t>(6 * i + 1)] = wall_y;
    return b;
  }

  std::array<double, nr> stage_weights() const {
    std::array<double, nr> w{};
    for (int i = 0; i < nx; ++i) w[static_cast<std::size_t>(i)] = state_weight;
    for (int j = 0; j < 3; ++j) w[static_cast<std::size_t>(nx + j)] = control_weight;
    return w;
  }
  std::array<double, nr_terminal> terminal_weights() const {
    std::array<double, nr_terminal> w{};
    w.fill(state_weight);
    return w;
  }
};

static_assert(ocp::check_model<HangingChain<1>>());
static_assert(ocp::check_model<HangingChain<3>>());
static_assert(ocp::check_model<HangingChain<8>>());

}  // namespace stride::models
