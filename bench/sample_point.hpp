#pragma once
// A physically sensible evaluation point of a shipped model, the same for every benchmark:
// small random states, the 3D point mass' CoM 1 m above the foot with forces near its weight,
// the chain's points spread along x (no spring near zero length).
#include <random>
#include <type_traits>
#include <vector>

#include <stride/models/point_mass_3d.hpp>

namespace stride::bench {

template <class M>
struct SamplePoint {
  std::vector<double> x, u, p;
  SamplePoint() : x(M::nx), u(M::nu), p(M::np) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uni(-0.1, 0.1);
    for (double& v : x) v = uni(rng);
    for (double& v : u) v = uni(rng);
    for (double& v : p) v = uni(rng);
    if constexpr (std::is_same_v<M, models::PointMass3d>) {
      x[2] = 1.0;
      for (double& f : u) f = 120.0 + 100 * uni(rng);
    }
    if constexpr (M::nu == 3 && M::nx % 6 == 0)  // the chain
      for (int i = 0; i < M::nx / 6; ++i) x[static_cast<std::size_t>(6 * i)] += 0.1 * (i + 1);
  }
};

}  // namespace stride::bench
