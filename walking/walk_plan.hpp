#pragma once
// A recorded walk as a plan in continuous time (issue 17), for the multibody truth
// (multibody_truth.hpp). Between two control samples every coordinate is the quintic that
// matches its position, velocity and acceleration at both samples (quintic Hermite). That is
// exactly what the closed loop moves along: the CoM's cubic under constant jerk, the height's
// quintics (§3.1), the yaw cubics, the swing foot's horizontal quintics (3.39)–(3.48) — only
// the swing height's apex, where two quintics meet inside one sample interval, is one quintic
// here. A toe angle follows its samples' angles, rates and accelerations: a support foot's
// (3.12), set per sample, has zero rate and acceleration there, so it moves between its sample
// values along a smooth step; a lifted foot's follows the closed loop's quintic back to flat. A
// push's velocity jump spreads over its sample interval.
//
// A foot is on the ground over a sample interval when it rests (velocity and acceleration zero)
// in the same place at both its samples: on the ground under it, flat or a stair's surface (3D
// runs).
#include <vector>

#include <Eigen/Core>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/swing_foot.hpp>

namespace stride::walking {

struct PlanPoint {
  double t = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero(),
                  com_acceleration = Eigen::Vector3d::Zero();
  double trunk_yaw = 0.0, trunk_yaw_rate = 0.0, trunk_yaw_acceleration = 0.0;
  FootState left, right;
  bool left_on_ground = false, right_on_ground = false;
};

class WalkPlan {
 public:
  /// The samples of a walk, `sample_time` apart (at least two); throws std::invalid_argument
  /// otherwise, or if their times are not that far apart.
  WalkPlan(const std::vector<WalkSample>& samples, double sample_time);
  WalkPlan(std::vector<WalkSample>&& samples, double sample_time) = delete;  // the plan refers to them

  /// The plan at t, clamped to [start_time(), end_time()].
  PlanPoint at(double t) const;

  double start_time() const { return samples_.front().t; }
  double end_time() const { return samples_.back().t; }

 private:
  const std::vector<WalkSample>& samples_;
  double sample_time_;
};

}  // namespace stride::walking
