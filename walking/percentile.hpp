#pragma once
// The q-quantile (0 ≤ q ≤ 1) of samples, linearly interpolated between the sorted values at
// q (n − 1); 0 for no samples. Solve-time statistics of the closed loops and their benchmarks.
#include <algorithm>
#include <vector>

namespace stride::walking {

inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double position = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(position);
  const double frac = position - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
}

}  // namespace stride::walking
