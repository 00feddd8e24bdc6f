#pragma once
// The multibody truth of a motion (issue 17): for the biped moving as given (configuration,
// velocities, accelerations; Biped::set_motion), MuJoCo's inverse dynamics (mj_inverse) give
// the generalised forces that motion needs. The free joint's rows are the ground's wrench on the
// robot — its force, and its moment about the waist — since nothing else acts from outside; the
// feet in contact carry it (robot/wrench_split.hpp), and what the joints' rows need beyond what
// the feet's wrenches bring through the legs' Jacobians is the joint torques
//   τ = (M q̈ + h − τ_passive)_joints − Σ_feet J_footᵀ w_foot
// (the joint ranges exert no force: Biped disables MuJoCo's constraints).
// The ground is flat; a flat foot touches it with its whole sole (the rectangle about the sole's
// centre), a foot whose heel is up only with its toe segment (the toe's rectangle about the toe
// joint, §3.3). A flat foot's wrench acts on the segment under its CoP: the heel part (the foot
// body) while the CoP is behind the toe joint, the toe segment when it is ahead — the least toe
// torque a unilateral contact allows, F^z times the CoP's distance ahead of the joint, and
// continuous (zero) as the CoP crosses it. The robot's CoP (ZMP) is where the total moment has no horizontal part on the
// ground plane: z^x = −M_O^y / F^z, z^y = M_O^x / F^z for the ground at height 0 (M_O about the
// point of the ground below the origin).
#include <array>
#include <cmath>

#include <Eigen/Core>

#include <stride/robot/biped.hpp>
#include <stride/robot/wrench_split.hpp>

namespace stride::robot {

enum class FootContact { None, Sole, Toe };

/// The actuated joints in the order of the torque vectors: the left leg's six joints
/// (kLegJointNames), the right leg's, the left toe, the right toe.
inline constexpr int kActuatedJoints = 14;
using JointVector = Eigen::Matrix<double, kActuatedJoints, 1>;

struct ContactState {
  FootContact contact = FootContact::None;
  ContactPatch patch;       // where it touches (world frame)
  FootWrench wrench;        // what it carries
  Eigen::Vector2d cop = Eigen::Vector2d::Constant(std::nan(""));  // its own CoP, patch frame [m]
  double margin = std::nan("");  // of that CoP to the patch's edges [m], > 0 inside
};

struct InverseDynamicsResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // the ground's total force [N]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // and moment about the world origin [N m]
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();     // on the ground plane [m]
  std::array<ContactState, 2> feet;                  // left, right
  JointVector torques = JointVector::Zero();         // [N m]
  JointVector rates = JointVector::Zero();           // the joints' velocities [rad/s]
  // The feet in contact can transmit the wrench: upward force, each foot's CoP in its rectangle.
  bool supported = false;
  // max |·| of the free joint's rows left once the feet's wrenches are applied (≈ 0) [N, N m].
  double root_residual = 0.0;
};

class InverseDynamics {
 public:
  InverseDynamics() = default;

  /// For the motion last set by biped.set_motion and the feet's contacts (at least one). The
  /// ground's height is that of the first foot in contact. Allocation-free after the first call
  /// while the wrench is supported (an unsupported split allocates the QP's message).
  /// Throws std::invalid_argument if no foot is in contact.
  const InverseDynamicsResult& compute(Biped& biped, const std::array<FootContact, 2>& contacts);

  /// The contact patch of a foot in the biped's current configuration.
  static ContactPatch patch(const Biped& biped, Side side, FootContact contact);

 private:
  WrenchSplit split_;
  InverseDynamicsResult result_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp_, jacr_;  // MuJoCo's layout
  Eigen::VectorXd generalised_;
};

}  // namespace stride::robot
