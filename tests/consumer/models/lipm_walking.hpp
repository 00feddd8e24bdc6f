#pragma once
// The user's own models/lipm_walking.hpp: a name stride also uses. "models/lipm_walking.hpp"
// must find this file, <stride/models/lipm_walking.hpp> stride's.
#include <array>
#include <string_view>

#include <stride/ocp/model.hpp>
#include <stride/ocp/scalar_math.hpp>

namespace user {

using namespace stride::math;  // abs, sqrt, if_else… resolve to stride's for every scalar

// A cart on a rail pushed by a force: x = (position, velocity), u = (force).
struct Cart {
  static constexpr std::string_view name = "user_cart";
  static constexpr int nx = 2, nu = 1, np = 0, nr = 3, nr_terminal = 2, nh = 0;
  static constexpr bool users_own_header = true;
  double mass = 0.5;  // [kg]: |F| ≤ 1 N reaches 1 m from rest to rest in 1.4 s

  template <class T>
  void dynamics(const T* x, const T* u, const T* /*p*/, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0] * (1.0 / mass);
  }
  template <class T>
  void stage_residual(const T* x, const T* u, const T* /*p*/, T* r) const {
    r[0] = x[0] - 1.0;  // go to position 1
    r[1] = x[1];
    r[2] = u[0];
  }
  template <class T>
  void terminal_residual(const T* x, const T* /*p*/, T* r) const {
    r[0] = x[0] - 1.0;
    r[1] = x[1];
  }
  template <class T>
  void path_constraints(const T*, const T*, const T*, T*) const {}
  stride::ocp::Bounds<nx, nu, nh> bounds() const {
    stride::ocp::Bounds<nx, nu, nh> b;
    b.u_lower = {-1.0};
    b.u_upper = {1.0};
    return b;
  }
  std::array<double, nr> stage_weights() const { return {1.0, 0.1, 0.01}; }
  std::array<double, nr_terminal> terminal_weights() const { return {100.0, 100.0}; }
};

static_assert(stride::ocp::check_model<Cart>());

}  // namespace user
