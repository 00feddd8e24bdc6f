#pragma once
// Simple bounds of a model: box bounds on states x and controls u, and the bounds
// h_lower <= h(x, u, p) <= h_upper of its general path constraints.
#include <array>
#include <limits>

namespace stride::ocp {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

template <int NX, int NU, int NH>
struct Bounds {
  template <int N>
  static constexpr std::array<double, N> filled(double value) {
    std::array<double, N> a{};
    a.fill(value);
    return a;
  }
  std::array<double, NX> x_lower = filled<NX>(-kInfinity);
  std::array<double, NX> x_upper = filled<NX>(kInfinity);
  std::array<double, NU> u_lower = filled<NU>(-kInfinity);
  std::array<double, NU> u_upper = filled<NU>(kInfinity);
  std::array<double, NH> h_lower = filled<NH>(-kInfinity);
  std::array<double, NH> h_upper = filled<NH>(kInfinity);
};

}  // namespace stride::ocp
