// Must NOT compile: stage_residual is written for double only, so it cannot be traced.
#include <stride/ocp/model.hpp>

struct DoubleOnly {
  static constexpr std::string_view name = "double_only";
  static constexpr int nx = 1, nu = 1, np = 0, nr = 1, nr_terminal = 1, nh = 0;
  template <class T> void dynamics(const T*, const T* u, const T*, T* xdot) const { xdot[0] = u[0]; }
  void stage_residual(const double* x, const double*, const double*, double* r) const { r[0] = x[0]; }
  template <class T> void terminal_residual(const T* x, const T*, T* r) const { r[0] = x[0]; }
  template <class T> void path_constraints(const T*, const T*, const T*, T*) const {}
  stride::ocp::Bounds<1, 1, 0> bounds() const { return {}; }
  std::array<double, 1> stage_weights() const { return {1.0}; }
  std::array<double, 1> terminal_weights() const { return {1.0}; }
};
static_assert(stride::ocp::check_model<DoubleOnly>());
