#pragma once
// What the three parts of the dense QP solver share (dense_qp.cpp: the solve loop and warm
// start; dense_qp_factorization.cpp: the factorisation and its updates; dense_qp_checks.cpp:
// input checks, infeasibility certificates, KKT residuals). Internal: not part of the API.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>

namespace stride::solvers::qp::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr int kRedundant = 2;  // state_ of an equality implied by the active ones: never added
inline constexpr int kSkipped = 3;    // state_ of an inequality found dependent and satisfied: rechecked at the end
inline constexpr int kMaxRefinements = 3;  // corrected seminormal steps after the first solve, at most
inline constexpr double kGramPivot = 1e-4;  // factor_by_gram: smallest accepted relative pivot
inline constexpr int kGramCacheLimit = 512; // n + m up to which the inner products are cached ((n + m)² doubles)
inline constexpr int kPolishPasses = 3;     // refinement steps of one polish() round, at most
inline constexpr int kMaxPolishRounds = 4;  // polish() rounds of one solve, at most

inline std::string dims(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "×" + std::to_string(cols);
}

// The Givens rotation (c, s) with c·a + s·b = h = √(a² + b²) and −s·a + c·b = 0.
struct Rotation {
  double c, s, h;
};
inline Rotation givens(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  if (scale == 0.0) return {1.0, 0.0, 0.0};
  const double h = scale > 1e-150 && scale < 1e150 ? std::sqrt(a * a + b * b) : std::hypot(a, b);
  return {a / h, b / h, h};
}

}  // namespace stride::solvers::qp::detail
