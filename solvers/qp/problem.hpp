#pragma once
// The dense QP  min ½ xᵀHx + gᵀx  s.t.  lb ≤ x ≤ ub,  lbA ≤ A x ≤ ubA.
#include <Eigen/Core>

namespace stride::solvers::qp {

/// The problem data; ±inf are allowed in lb, ub, lbA, ubA (no bound on that side), lb == ub
/// makes an equality.
struct QpProblem {
  Eigen::MatrixXd H;    // [n × n], symmetric positive definite
  Eigen::VectorXd g;    // [n]
  Eigen::MatrixXd A;    // [m × n] (0 × n or 0 × 0 when m = 0)
  Eigen::VectorXd lb;   // [n]
  Eigen::VectorXd ub;   // [n]
  Eigen::VectorXd lbA;  // [m]
  Eigen::VectorXd ubA;  // [m]

  int n() const { return static_cast<int>(g.size()); }
  int m() const { return static_cast<int>(lbA.size()); }
};

}  // namespace stride::solvers::qp
