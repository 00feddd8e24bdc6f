#include <stride/robot/wrench_split.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace stride::robot {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kVariables = 12;    // f_1, m_1, f_2, m_2
constexpr int kEqualities = 6;    // the total force and moment
constexpr int kRowsPerFoot = 5;   // f^z ≥ 0, the CoP's four edges

Matrix3d cross_matrix(const Vector3d& v) {
  Matrix3d c;
  c << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return c;
}

solvers::qp::QpProblem problem(int rows) {
  solvers::qp::QpProblem p;
  p.H = Eigen::MatrixXd::Zero(kVariables, kVariables);
  for (int foot = 0; foot < 2; ++foot)
    for (int i = 0; i < 3; ++i) {
      p.H(6 * foot + i, 6 * foot + i) = 2.0;
      p.H(6 * foot + 3 + i, 6 * foot + 3 + i) = 2.0 / (WrenchSplit::kMomentLength * WrenchSplit::kMomentLength);
    }
  p.g = Eigen::VectorXd::Zero(kVariables);
  p.A = Eigen::MatrixXd::Zero(rows, kVariables);
  p.lb = Eigen::VectorXd::Constant(kVariables, -kInfinity);
  p.ub = Eigen::VectorXd::Constant(kVariables, kInfinity);
  p.lbA = Eigen::VectorXd::Constant(rows, -kInfinity);
  p.ubA = Eigen::VectorXd::Zero(rows);
  return p;
}

// The equalities (rows 0..5): Σ f_i = F, Σ m_i + c_i × f_i = M.
void set_equalities(solvers::qp::QpProblem& p, const Vector3d& force, const Vector3d& moment,
                    const ContactPatch& a, const ContactPatch& b) {
  p.A.topRows(kEqualities).setZero();
  const ContactPatch* patch[2] = {&a, &b};
  for (int foot = 0; foot < 2; ++foot) {
    p.A.block<3, 3>(0, 6 * foot).setIdentity();
    p.A.block<3, 3>(3, 6 * foot) = cross_matrix(patch[foot]->origin);
    p.A.block<3, 3>(3, 6 * foot + 3).setIdentity();
  }
  p.lbA.head<3>() = p.ubA.head<3>() = force;
  p.lbA.segment<3>(3) = p.ubA.segment<3>(3) = moment;
}

}  // namespace

Eigen::Vector2d patch_cop(const ContactPatch& patch, const FootWrench& w) {
  const Vector3d f = patch.rotation.transpose() * w.force, m = patch.rotation.transpose() * w.moment;
  if (!(f.z() > 0.0)) return Eigen::Vector2d::Constant(std::nan(""));
  return {-m.y() / f.z(), m.x() / f.z()};
}

double rectangle_margin(const SoleRectangle& r, const Eigen::Vector2d& p) {
  const double dx = std::max(r.x_min - p.x(), p.x() - r.x_max), dy = std::max(r.y_min - p.y(), p.y() - r.y_max);
  if (dx <= 0.0 && dy <= 0.0) return -std::max(dx, dy);
  return -std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
}

WrenchSplit::WrenchSplit()
    : inequalities_(kVariables, kEqualities + 2 * kRowsPerFoot),
      equalities_(kVariables, kEqualities),
      with_rows_(problem(kEqualities + 2 * kRowsPerFoot)),
      without_rows_(problem(kEqualities)) {}

const WrenchSplit::Result& WrenchSplit::split(const Vector3d& force, const Vector3d& moment, const ContactPatch& first,
                                              const ContactPatch* second) {
  Result& r = result_;
  r.feet = {};
  if (!second) {  // the one foot carries it all
    r.feet[0].force = force;
    r.feet[0].moment = moment - first.origin.cross(force);
    const Eigen::Vector2d cop = patch_cop(first, r.feet[0]);
    r.supported = std::isfinite(cop.x()) && rectangle_margin(first.rectangle, cop) >= 0.0;
    return r;
  }
  set_equalities(with_rows_, force, moment, first, *second);
  const ContactPatch* patch[2] = {&first, second};
  for (int foot = 0; foot < 2; ++foot) {
    // Rows in the patch frame: f′ = Rᵀf, m′ = Rᵀm, each a row of Rᵀ.
    const Matrix3d Rt = patch[foot]->rotation.transpose();
    const SoleRectangle& box = patch[foot]->rectangle;
    const int row = kEqualities + kRowsPerFoot * foot, f = 6 * foot, m = 6 * foot + 3;
    auto A = with_rows_.A.middleRows(row, kRowsPerFoot);
    A.setZero();
    A.block<1, 3>(0, f) = -Rt.row(2);                                          // −f′z ≤ 0
    A.block<1, 3>(1, m) = -Rt.row(1), A.block<1, 3>(1, f) = -box.x_max * Rt.row(2);  // −m′y − x_max f′z ≤ 0
    A.block<1, 3>(2, m) = Rt.row(1), A.block<1, 3>(2, f) = box.x_min * Rt.row(2);    // m′y + x_min f′z ≤ 0
    A.block<1, 3>(3, m) = Rt.row(0), A.block<1, 3>(3, f) = -box.y_max * Rt.row(2);   // m′x − y_max f′z ≤ 0
    A.block<1, 3>(4, m) = -Rt.row(0), A.block<1, 3>(4, f) = box.y_min * Rt.row(2);   // −m′x + y_min f′z ≤ 0
  }
  const solvers::qp::QpResult* solution = &inequalities_.solve(with_rows_);
  r.supported = solution->status == solvers::qp::QpStatus::Solved;
  if (!r.supported) {
    set_equalities(without_rows_, force, moment, first, *second);
    solution = &equalities_.solve(without_rows_);
  }
  for (int foot = 0; foot < 2; ++foot) {
    r.feet[foot].force = solution->x.segment<3>(6 * foot);
    r.feet[foot].moment = solution->x.segment<3>(6 * foot + 3);
  }
  return r;
}

}  // namespace stride::robot
