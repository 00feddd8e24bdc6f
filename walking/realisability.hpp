#pragma once
// Whether a walk of the linear MPC can be executed by the biped (issue 16, §3.2): for each
// control sample, both legs' inverse kinematics (robot/biped.hpp) for the waist — placed under
// the CoM at a fixed offset, the thesis' assumption — upright and turned by the trunk yaw, and
// each foot at its pose (the support foot on the ground, the other on its swing trajectory),
// turned about its toe joint by its toe angle (§3.3). With active toes the toe need not follow
// its reference (3.12): if a leg fails at it, the toe's range is searched for an angle at which
// the leg reaches, in steps of kToeSearchStep.
#include <optional>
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
  /// sample is not, for the reason stance_problem() gives. A given `com_offset` replaces the
  /// measured one (e.g. the one the CoM polygons of robot/reachable_set.hpp assume).
  RealisabilityCheck(robot::Biped biped, const Robot& robot, std::optional<Eigen::Vector3d> com_offset = {},
                     bool active_toes = false);

  static constexpr double kToeSearchStep = 0.0872664625997164788;  // 5° [rad]

  /// Whether the sample's legs reach; with active toes, `toe_left`/`toe_right` (if given) receive
  /// the toe angles used.
  SampleRealisability check(const WalkSample& sample, double* toe_left = nullptr, double* toe_right = nullptr) const;

  /// CoM − waist, in the waist frame [m].
  const Eigen::Vector3d& com_offset() const { return com_offset_; }
  const robot::Biped& biped() const { return biped_; }
  /// The standing stance the offset is measured in (valid if stance_problem() is empty).
  const robot::BipedConfiguration& stance() const { return stance_; }
  /// Empty, or why the biped cannot stand at the robot's CoM height and feet distance.
  const std::string& stance_problem() const { return stance_problem_; }

 private:
  robot::Biped biped_;
  std::string stance_problem_;
  robot::BipedConfiguration stance_;
  Eigen::Vector3d com_offset_ = Eigen::Vector3d::Zero();
  bool active_toes_ = false;
};

/// Sets the sample's realisable and limit_violation, and counts it into the metrics'
/// unrealisable_samples, unreachable_samples, worst_limit_violation, first_unrealisable_*; with
/// active toes, the feet's toe angles become the ones the legs used.
void record_realisability(const RealisabilityCheck& check, WalkSample& sample, WalkMetrics& metrics);

}  // namespace stride::walking
