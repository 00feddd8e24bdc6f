#pragma once
// Bitwise equality of two matrices: the cheap test of "unchanged since last time" that the
// caches of the condenser and the dense QP solver rely on (memcmp, several times faster than a
// coefficient-wise compare). A −0.0 vs 0.0 difference only costs a recomputation, and a cached
// matrix holds no NaN, so "equal" is never wrong.
#include <cstring>

#include <Eigen/Core>

namespace stride::solvers {

inline bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 ||  // (memcmp of a null pointer, even for 0 bytes, is undefined)
          std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}

}  // namespace stride::solvers
