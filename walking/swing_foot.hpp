#pragma once
// The trajectory of a foot in the air (thesis §3.6.4, (3.39)–(3.48)). Each horizontal axis is
// one quintic in τ = t − t0 from the foot's state (p0, ṗ0, p̈0) at t0 to the previewed landing
// position p_n at the touchdown instant t_d with zero velocity and acceleration there; its
// coefficients are linear in p_n, which is what lets the MPC move the landing each sample.
//
// Also, for plots and the simulation's kinematics:
//  - yaw: a cubic from the current yaw and yaw rate to the landing yaw with zero final rate
//    (§2.8.5 point 7: third-order polynomials between foot orientations);
//  - height: two quintic pieces, lift-off → apex (z = step_height at the middle of the swing)
//    → touchdown (z = 0), each with zero velocity and acceleration at its ends, so the height
//    is C² with ż = 0 at lift-off, apex and touchdown. From rest on the ground the rise is
//    h (10 s³ − 15 s⁴ + 6 s⁵), s the phase of the half swing, and the descent its mirror image.
//
// Outside [t0, t_d] the trajectory clamps: before t0 it is the initial state, from t_d on the
// foot has landed at (p_n, 0) with the landing yaw, at rest.
#include <Eigen/Core>

namespace stride::walking {

/// A foot's Cartesian state (world frame, z up) and its yaw with rate and acceleration.
struct FootState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;               // [rad]
  double yaw_rate = 0.0;          // [rad/s]
  double yaw_acceleration = 0.0;  // [rad/s²]
  double toe_angle = 0.0;         // [rad]: the heel lifted about the toe joint (§3.3)
  double toe_rate = 0.0, toe_acceleration = 0.0;  // [rad/s], [rad/s²]
};

/// Coefficients (a, b, c, d, e, f) of q(τ) = a τ⁵ + b τ⁴ + c τ³ + d τ² + e τ + f, as in (3.39).
using QuinticCoefficients = Eigen::Matrix<double, 6, 1>;

class SwingFootTrajectory {
 public:
  static constexpr double kDefaultStepHeight = 0.05;  // [m]

  /// A foot at rest at the origin (landed at t = 0).
  SwingFootTrajectory() = default;

  /// Lift-off at t0 from `now`: plans the swing to `landing` (x, y; z = 0) with `landing_yaw`
  /// at `touchdown`, apex `step_height` above the ground at (t0 + touchdown) / 2. Started from
  /// a mid-flight state, the horizontal axes and yaw are exactly what replan() gives, but the
  /// height rises again to its apex at the middle of [t0, touchdown]; use replan() to keep the
  /// apex. Throws std::invalid_argument for touchdown <= t0, a negative step height or any
  /// non-finite input.
  void start(const FootState& now, double t0, const Eigen::Vector2d& landing, double landing_yaw,
             double touchdown, double step_height = kDefaultStepHeight);

  /// Mid-flight replanning at time t (start_time() <= t < touchdown_time()): restarts the
  /// horizontal quintics and the yaw cubic from at(t) towards the new landing and touchdown
  /// (C² horizontally, C¹ in yaw at t) and keeps the lift-off instant and step height, so the
  /// apex stays at the middle of [lift-off, touchdown] (the height is unchanged if touchdown
  /// is). Throws std::invalid_argument as start() does, or if t is outside the flight.
  void replan(double t, const Eigen::Vector2d& landing, double landing_yaw, double touchdown);

  /// The state at time t, clamped outside [start_time(), touchdown_time()]. Allocation-free;
  /// a NaN time gives NaN values.
  FootState at(double t) const;

  double start_time() const { return t0_; }           // of the current plan (last replan)
  double lift_off_time() const { return lift_off_; }  // of the swing
  double touchdown_time() const { return touchdown_; }
  const Eigen::Vector2d& landing() const { return landing_; }
  double landing_yaw() const { return landing_yaw_; }
  double step_height() const { return step_height_; }
  /// The quintic of horizontal axis 0 (x) or 1 (y) in τ = t − start_time(), coefficients of
  /// (3.39) in the order (a, b, c, d, e, f) of (3.43)–(3.48).
  const QuinticCoefficients& horizontal_coefficients(int axis) const;

 private:
  void plan(const FootState& now, double t0, double apex_time);

  FootState initial_;  // the state at t0_
  double t0_ = 0.0, lift_off_ = 0.0, touchdown_ = 0.0, apex_time_ = 0.0;
  Eigen::Vector2d landing_ = Eigen::Vector2d::Zero();
  double landing_yaw_ = 0.0, step_height_ = kDefaultStepHeight;
  QuinticCoefficients x_ = QuinticCoefficients::Zero(), y_ = QuinticCoefficients::Zero();
  // Height: `rise_` on [t0_, apex_time_) if t0_ < apex_time_, then `descent_` from
  // descent_start_ = max(t0_, apex_time_) to touchdown; each in τ from its own start.
  QuinticCoefficients rise_ = QuinticCoefficients::Zero(), descent_ = QuinticCoefficients::Zero();
  double descent_start_ = 0.0;
  Eigen::Vector4d yaw_ = Eigen::Vector4d::Zero();  // cubic (a, b, c, d) of a τ³ + b τ² + c τ + d
};

}  // namespace stride::walking
