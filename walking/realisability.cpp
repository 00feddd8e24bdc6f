#include <stride/walking/realisability.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace stride::walking {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix(); }

robot::Pose ankle_of(const FootState& foot, const robot::LegGeometry& leg) {
  return robot::foot_ankle_pose(leg, foot.position, foot.yaw, foot.toe_angle);
}

}  // namespace

RealisabilityCheck::RealisabilityCheck(robot::Biped biped, const Robot& robot, std::optional<Vector3d> com_offset,
                                       bool active_toes)
    : biped_(std::move(biped)), active_toes_(active_toes) {
  // The standing stance: soles flat at (0, ±d/2, 0); the waist upright where it puts the CoM at
  // (0, 0, com_height), above the feet's middle (a fixed point: the legs are 30 % of the mass,
  // so each step shrinks the error about threefold).
  FootState left, right;
  left.position = Vector3d(0.0, 0.5 * robot.feet_distance, 0.0);
  right.position = Vector3d(0.0, -0.5 * robot.feet_distance, 0.0);
  robot::BipedConfiguration stance;
  biped_.set_configuration(stance);  // legs straight: the CoM's height above the waist, to start
  stance.waist.position = Vector3d(0.0, 0.0, robot.com_height - biped_.com().z());
  for (int iteration = 0; iteration < 100; ++iteration) {
    for (robot::Side side : {robot::Side::Left, robot::Side::Right}) {
      const robot::LegIk ik = biped_.leg_ik(side, stance.waist, ankle_of(side == robot::Side::Left ? left : right, biped_.leg(side)));
      if (ik.status != robot::IkStatus::Solved) {
        char text[160];
        std::snprintf(text, sizeof text, "the biped cannot stand with its CoM at %.3f m and its feet %.3f m apart: ",
                      robot.com_height, robot.feet_distance);
        stance_problem_ = text + ik.message;
        return;
      }
      (side == robot::Side::Left ? stance.left : stance.right) = ik.q;
    }
    biped_.set_configuration(stance);
    const Vector3d error = Vector3d(0.0, 0.0, robot.com_height) - biped_.com();
    if (error.norm() < 1e-12) break;
    stance.waist.position += error;
  }
  com_offset_ = com_offset ? *com_offset : Vector3d(biped_.com() - stance.waist.position);  // the waist is unrotated
  stance_ = stance;
}

SampleRealisability RealisabilityCheck::check(const WalkSample& s, double* toe_left, double* toe_right) const {
  robot::Pose waist;
  waist.rotation = yaw_rotation(s.trunk_yaw);
  waist.position = Vector3d(s.com(0), s.com(3), s.com_height) - waist.rotation * com_offset_;
  SampleRealisability r;
  if (!stance_problem_.empty()) {
    r.realisable = false;
    r.unreachable = true;
    r.reason = stance_problem_;
    return r;
  }
  for (robot::Side side : {robot::Side::Left, robot::Side::Right}) {
    const FootState& foot = side == robot::Side::Left ? s.left : s.right;
    double* toe_used = side == robot::Side::Left ? toe_left : toe_right;
    if (toe_used) *toe_used = foot.toe_angle;
    const robot::LegGeometry& leg = biped_.leg(side);
    const robot::LegIk ik = biped_.leg_ik(side, waist, ankle_of(foot, leg));
    if (ik.status == robot::IkStatus::Solved) continue;
    bool solved = false;  // active toes: another angle of the toe's range
    for (double toe = leg.toe_limits.first; active_toes_ && !solved && toe <= leg.toe_limits.second + 1e-12;
         toe += kToeSearchStep) {
      FootState turned = foot;
      turned.toe_angle = toe;
      if (biped_.leg_ik(side, waist, ankle_of(turned, leg)).status != robot::IkStatus::Solved) continue;
      solved = true;
      if (toe_used) *toe_used = toe;
    }
    if (solved) continue;
    if (r.realisable) r.reason = ik.message;
    r.realisable = false;
    r.unreachable |= ik.status == robot::IkStatus::Unreachable;
    r.limit_violation = std::max(r.limit_violation, ik.limit_violation);
  }
  return r;
}

void record_realisability(const RealisabilityCheck& check, WalkSample& s, WalkMetrics& m) {
  const SampleRealisability r = check.check(s, &s.left.toe_angle, &s.right.toe_angle);
  s.realisable = r.realisable;
  s.limit_violation = r.limit_violation;
  if (r.realisable) return;
  if (m.unrealisable_samples++ == 0) {
    m.first_unrealisable_time = s.t;
    m.first_unrealisable_reason = r.reason;
  }
  m.unreachable_samples += r.unreachable ? 1 : 0;
  m.worst_limit_violation = std::max(m.worst_limit_violation, r.limit_violation);
}

}  // namespace stride::walking
