#pragma once
// Random strictly convex QPs, feasible by construction, for the QP solver tests (dense QP
// against KKT conditions, against Ipopt, soft constraints).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <stride/solvers/qp/problem.hpp>

namespace stride::testing {

using solvers::qp::QpProblem;

struct RandomQpOptions {
  double equality_probability = 0.0;   // per bound and per row: lb = ub at the feasible point
  double tight_probability = 0.2;      // a side passing through the feasible point
  int duplicate_rows = 0;              // copies of random rows (exact, and scaled by 2)
};

// A strictly convex QP, feasible by construction: the constraints are built around a random
// point x_feasible. H = MᵀM + 0.01 I.
inline QpProblem random_qp(std::mt19937& rng, int n, int m, const RandomQpOptions& o = {}) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  QpProblem p;
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  p.H = M.transpose() * M + 0.01 * Eigen::MatrixXd::Identity(n, n);
  p.g = Eigen::VectorXd::NullaryExpr(n, [&] { return 5.0 * normal(rng); });
  const Eigen::VectorXd x_feasible = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  // lo ≤ v ≤ hi around v: each side infinite, tight or at a random margin.
  const auto sides = [&](double v, double& lo, double& hi) {
    if (uniform(rng) < o.equality_probability) {
      lo = hi = v;
      return;
    }
    const auto side = [&] {
      const double u = uniform(rng);
      return u < 0.25 ? std::numeric_limits<double>::infinity() : u < 0.25 + o.tight_probability ? 0.0 : std::abs(normal(rng));
    };
    lo = v - side();
    hi = v + side();
  };
  p.lb.resize(n);
  p.ub.resize(n);
  for (int i = 0; i < n; ++i) sides(x_feasible(i), p.lb(i), p.ub(i));
  const int base = std::max(0, m - o.duplicate_rows);
  p.A.resize(m, n);
  p.lbA.resize(m);
  p.ubA.resize(m);
  for (int k = 0; k < base; ++k) {
    p.A.row(k) = Eigen::RowVectorXd::NullaryExpr(n, [&] { return normal(rng); });
    sides(p.A.row(k).dot(x_feasible), p.lbA(k), p.ubA(k));
  }
  for (int k = base; k < m; ++k) {  // degenerate: parallel copies of earlier rows
    const int source = base > 0 ? static_cast<int>(rng() % static_cast<unsigned>(base)) : -1;
    const double factor = (k % 2) ? 2.0 : 1.0;
    if (source < 0) {
      p.A.row(k).setZero();
      p.lbA(k) = -1.0;
      p.ubA(k) = 1.0;
      continue;
    }
    p.A.row(k) = factor * p.A.row(source);
    p.lbA(k) = factor * p.lbA(source);
    p.ubA(k) = factor * p.ubA(source);
  }
  return p;
}

}  // namespace stride::testing
