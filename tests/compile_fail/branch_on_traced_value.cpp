// A model that branches on a traced value: the compile error must say to write if_else.
#include <stride/ocp/model_functions.hpp>

struct Branching {
  static constexpr std::string_view name = "branching";
  static constexpr int nx = 1, nu = 1, np = 0, nr = 1, nr_terminal = 1, nh = 0;
  template <class T> void dynamics(const T* x, const T* u, const T*, T* xdot) const {
    if (x[0] < 0.0) xdot[0] = u[0];  // wrong: the trace would keep one branch
    else xdot[0] = -u[0];
  }
  template <class T> void stage_residual(const T* x, const T*, const T*, T* r) const { r[0] = x[0]; }
  template <class T> void terminal_residual(const T* x, const T*, T* r) const { r[0] = x[0]; }
  template <class T> void path_constraints(const T*, const T*, const T*, T*) const {}
  stride::ocp::Bounds<nx, nu, nh> bounds() const { return {}; }
  std::array<double, nr> stage_weights() const { return {1.0}; }
  std::array<double, nr_terminal> terminal_weights() const { return {1.0}; }
};

int main() { return static_cast<int>(stride::ocp::model_functions(Branching{}).size()); }
