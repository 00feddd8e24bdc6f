#include <stride/integrators/butcher_table.hpp>

#include <cmath>
#include <stdexcept>

namespace stride::integrators {

void ButcherTable::validate() const {
  const int s = stages();
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("Butcher table '" + name + "': " + why);
  };
  if (s < 1) fail("has no stages");
  if (static_cast<int>(a.size()) != s * s || static_cast<int>(c.size()) != s)
    fail("a must be " + std::to_string(s) + "x" + std::to_string(s) + " and c have " + std::to_string(s) + " entries");
  double sum_b = 0;
  for (int i = 0; i < s; ++i) {
    sum_b += b[static_cast<std::size_t>(i)];
    double row = 0;
    for (int j = 0; j < s; ++j) {
      if (j >= i && coefficient(i, j) != 0.0)
        fail("a(" + std::to_string(i) + "," + std::to_string(j) + ") != 0: not an explicit method");
      row += coefficient(i, j);
    }
    if (std::fabs(row - c[static_cast<std::size_t>(i)]) > 1e-14)
      fail("c[" + std::to_string(i) + "] differs from the row sum of a");
  }
  if (std::fabs(sum_b - 1.0) > 1e-14) fail("the weights b do not sum to 1");
}

ButcherTable ButcherTable::euler() { return {"euler", 1, {0.0}, {1.0}, {0.0}}; }

ButcherTable ButcherTable::midpoint() {
  return {"midpoint", 2, {0.0, 0.0, 0.5, 0.0}, {0.0, 1.0}, {0.0, 0.5}};
}

ButcherTable ButcherTable::heun() {
  return {"heun", 2, {0.0, 0.0, 1.0, 0.0}, {0.5, 0.5}, {0.0, 1.0}};
}

ButcherTable ButcherTable::rk4() {
  return {"rk4", 4,
          {0.0, 0.0, 0.0, 0.0,  //
           0.5, 0.0, 0.0, 0.0,  //
           0.0, 0.5, 0.0, 0.0,  //
           0.0, 0.0, 1.0, 0.0},
          {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0},
          {0.0, 0.5, 0.5, 1.0}};
}

ButcherTable ButcherTable::by_name(std::string_view name) {
  for (ButcherTable t : {euler(), midpoint(), heun(), rk4()})
    if (t.name == name) return t;
  throw std::invalid_argument("unknown Runge-Kutta method '" + std::string(name) +
                              "'; known: euler, midpoint, heun, rk4");
}

}  // namespace stride::integrators
