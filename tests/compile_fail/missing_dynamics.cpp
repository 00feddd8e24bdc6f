// Must NOT compile: the model has no dynamics. The test checks the compiler's message names it.
#include <stride/ocp/model.hpp>

struct NoDynamics {
  static constexpr std::string_view name = "no_dynamics";
  static constexpr int nx = 1, nu = 1, np = 0, nr = 1, nr_terminal = 1, nh = 0;
  template <class T> void stage_residual(const T* x, const T*, const T*, T* r) const { r[0] = x[0]; }
  template <class T> void terminal_residual(const T* x, const T*, T* r) const { r[0] = x[0]; }
  template <class T> void path_constraints(const T*, const T*, const T*, T*) const {}
  stride::ocp::Bounds<1, 1, 0> bounds() const { return {}; }
  std::array<double, 1> stage_weights() const { return {1.0}; }
  std::array<double, 1> terminal_weights() const { return {1.0}; }
};
static_assert(stride::ocp::check_model<NoDynamics>());
