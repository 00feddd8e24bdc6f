#pragma once
// How the ground's wrench on the biped divides between its feet (issue 17). In single support
// the one foot in contact carries all of it. In double support the split is not determined by
// the motion (a closed chain); stride's rule is the least-squares one among the wrenches the
// feet can transmit:
//   minimise   Σ_i ‖f_i‖² + ‖m_i‖² / ℓ²
//   subject to Σ_i f_i = F,  Σ_i (m_i + c_i × f_i) = M_O          (the total, about the origin)
//              f_i^z ≥ 0 and foot i's CoP −m_i'^y / f_i^z, m_i'^x / f_i^z inside its contact
//              rectangle (′: in the patch's frame)
// with m_i about the patch origin c_i on the ground and ℓ = kMomentLength. A small ℓ makes
// moments costly, so each foot's CoP stays near its patch origin and the vertical load goes to
// the feet in proportion to the total CoP's closeness (the lever rule) as far as the rectangles
// allow. Friction is not limited: the tangential force splits by the same objective. When no
// such split exists (the total CoP outside the convex hull of both rectangles, or no upward
// force) — or the QP ends otherwise than solved — the rule drops the inequalities (least
// squares under the two equalities alone) and says the wrench is not supported. Solved with
// stride's dense QP (solvers/qp), allocation-free after construction while the split is
// supported (an unsupported one allocates the QP's message).
#include <array>

#include <Eigen/Core>

#include <stride/robot/biped.hpp>
#include <stride/solvers/qp/dense_qp.hpp>
#include <stride/solvers/qp/problem.hpp>

namespace stride::robot {

/// A foot's contact with flat ground: the origin of its rectangle (on the ground), the frame
/// whose x, y axes the rectangle is given in (z up), and the rectangle.
struct ContactPatch {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  SoleRectangle rectangle;
};

/// A wrench on one foot: force and moment about its patch origin, world frame [N], [N m].
struct FootWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
};

/// The foot's own CoP in its patch frame (relative to the origin) [m]; NaN without upward force.
Eigen::Vector2d patch_cop(const ContactPatch& patch, const FootWrench& wrench);
/// Signed distance of a point (patch frame) to the rectangle's edges [m]: > 0 inside, < 0 outside.
double rectangle_margin(const SoleRectangle& rectangle, const Eigen::Vector2d& point);

class WrenchSplit {
 public:
  static constexpr double kMomentLength = 0.01;  // ℓ [m]

  WrenchSplit();

  struct Result {
    std::array<FootWrench, 2> feet;
    bool supported = false;  // each loaded foot's CoP within its rectangle, its force upward
  };

  /// The total wrench (force, moment about the world origin) split over the patches; two
  /// patches (double support) or one (`second` null).
  const Result& split(const Eigen::Vector3d& force, const Eigen::Vector3d& moment, const ContactPatch& first,
                      const ContactPatch* second = nullptr);

 private:
  solvers::qp::DenseQpSolver inequalities_, equalities_;
  solvers::qp::QpProblem with_rows_, without_rows_;
  Result result_;
};

}  // namespace stride::robot
