#pragma once
// Explicit Runge–Kutta methods as Butcher tables: stages s, a[s × s] strictly lower
// triangular (row-major), weights b[s], nodes c[s].
#include <string>
#include <string_view>
#include <vector>

namespace stride::integrators {

struct ButcherTable {
  std::string name;
  int order = 0;          // classical order of accuracy
  std::vector<double> a;  // a[i * stages + j], j < i
  std::vector<double> b;  // [stages]
  std::vector<double> c;  // [stages]

  int stages() const { return static_cast<int>(b.size()); }
  double coefficient(int i, int j) const { return a[static_cast<std::size_t>(i * stages() + j)]; }

  /// Checks shapes, explicitness (a strictly lower triangular), Σ b = 1 and c_i = Σ_j a_ij;
  /// throws std::invalid_argument naming the table and the violated condition.
  void validate() const;

  static ButcherTable euler();
  static ButcherTable midpoint();
  static ButcherTable heun();
  static ButcherTable rk4();
  /// "euler", "midpoint", "heun" or "rk4"; throws std::invalid_argument listing them.
  static ButcherTable by_name(std::string_view name);
};

}  // namespace stride::integrators
