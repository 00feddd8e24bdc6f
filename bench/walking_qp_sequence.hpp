#pragma once
// The QPs of chapter 2's velocity-tracking walking MPC along a receding-horizon run, the QP
// suite's (and bench_qp's) test sequence: jerk controls of both axes over N samples (2.38),
// (2.40)–(2.46), the CoP kept within ±(0.07, 0.04) m of a previewed foot that steps 0.24 m every
// 8 samples, alternating ±0.1 m laterally, |velocity| ≤ 0.5 m/s, |jerk| ≤ 50 m/s³, and eight rows
// coupling the axes' first jerks (|j_x + j_y| ≤ 60). n = 2N variables, m = 4N + 8 constraints:
// N = 18 gives 36 × 80, N = 32 gives 64 × 136. Each QP's first jerks, from its cold solve, drive
// the exact plant to the next sample.
#include <vector>

#include <stride/solvers/qp/dense_qp.hpp>

namespace stride::bench {

/// `samples` QPs; throws std::runtime_error naming the sample if a cold solve fails.
std::vector<solvers::qp::QpProblem> walking_qp_sequence(int N, int samples);

/// The working set of the previous sample shifted by one: per block of N rows, row k takes row
/// k + 1, the last row of each block inactive (a warm start along the sequence).
template <class T>
void shift_by_one_sample(const std::vector<T>& sides, int N, std::vector<T>& out) {
  out.assign(sides.size(), T{});
  for (std::size_t block = 0; block + static_cast<std::size_t>(N) <= sides.size(); block += static_cast<std::size_t>(N))
    for (int k = 0; k + 1 < N; ++k)
      out[block + static_cast<std::size_t>(k)] = sides[block + static_cast<std::size_t>(k) + 1];
}

}  // namespace stride::bench
