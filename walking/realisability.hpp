#pragma once
// Whether a walk of the linear MPC can be executed by the biped (issue 16, §3.2): for each
// control sample, both legs' inverse kinematics (robot/biped.hpp) for the waist — placed under
// the CoM at a fixed offset, the thesis' assumption — upright and turned by the trunk yaw, and
// each foot flat at its pose (the support foot on the ground, the other on its swing
// trajectory).
#include <string>

#include <Eigen/Core>

#include <stride/robot/biped.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct SampleRealisability {
  bool realisable = true;
  bool unreachable = false;      // a leg too short (or folded) for its foot, whatever its angles
  double limit_violation = 0.0;  // the largest excess of a joint over its range [rad]
  std::string reason;            // the first leg's IK message, if not realisable
};

class RealisabilityCheck {
 public:
  /// The CoM offset is measured on `biped` standing with its soles flat at ±feet_distance/2 and
  /// its CoM at robot.com_height above them. If that stance itself is not realisable, every
  /// sample is not, for the reason stance_problem() gives.
  RealisabilityCheck(robot::Biped biped, const Robot& robot);

  SampleRealisability check(const WalkSample& sample) const;

  /// CoM − waist, in the waist frame [m].
  const Eigen::Vector3d& com_offset() const { return com_offset_; }
  const robot::Biped& biped() const { return biped_; }
  /// Empty, or why the biped cannot stand at the robot's CoM height and feet distance.
  const std::string& stance_problem() const { return stance_problem_; }

 private:
  robot::Biped biped_;
  std::string stance_problem_;
  Eigen::Vector3d com_offset_ = Eigen::Vector3d::Zero();
};

/// Sets the sample's realisable and limit_violation, and counts it into the metrics'
/// unrealisable_samples, unreachable_samples, worst_limit_violation, first_unrealisable_*.
void record_realisability(const RealisabilityCheck& check, WalkSample& sample, WalkMetrics& metrics);

}  // namespace stride::walking
