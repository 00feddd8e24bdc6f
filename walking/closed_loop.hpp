#pragma once
// A scenario in closed loop (issue 5): the walking MPC (walking_mpc.hpp) drives the exact
// jerk-controlled LIPM — the plant integrates the applied jerk exactly over each sample, pushes
// change the CoM velocity instantaneously at their times — while the gait schedule moves the
// supports and the foot in the air follows the quintics of (3.39)–(3.48) towards the landing
// the MPC plans. One sample per control period is recorded, with the metrics of the thesis'
// claims (CoP margin, mean velocity per reference segment, solve times).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <stride/walking/gait_schedule.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/swing_foot.hpp>
#include <stride/walking/walking_mpc.hpp>

namespace stride::walking {

struct WalkSample {
  double t = 0.0;
  Support support = Support::Double;
  Eigen::Matrix<double, 6, 1> com = Eigen::Matrix<double, 6, 1>::Zero();  // (c, ċ, c̈) per axis
  double com_height = 0.0;  // c^z, constant or predefined (§3.1)
  double com_height_rate = 0.0, com_height_acceleration = 0.0;            // ċ^z, c̈^z
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();                          // z = c − (h/g) c̈
  FootState left, right;  // the foot in the air on its swing trajectory
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  // (vx, vy) trunk frame, wz: in force
  double trunk_yaw = 0.0, trunk_yaw_rate = 0.0, trunk_yaw_acceleration = 0.0;
  Eigen::Vector2d planned_landing = Eigen::Vector2d::Constant(std::nan(""));
  int qp_iterations = 0, qp_variables = 0, qp_constraints = 0;
  double solve_us = 0.0;  // the whole controller step: QP assembly and solve
  double qp_us = 0.0;     // the QP solve alone
  bool infeasible = false;
  bool inaccurate = false;  // its QP solution passed only approximately (MpcSolution::inaccurate)
  // The biped's legs can take this sample's waist and feet (realisability.hpp); if not, the
  // largest excess of a joint over its range [rad] (0 if a leg is merely too short).
  bool realisable = true;
  double limit_violation = 0.0;
};

struct SegmentMetrics {
  double start = 0.0, end = 0.0;  // [s]
  Eigen::Vector2d reference = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_velocity = Eigen::Vector2d::Zero();  // of the two-step mean velocity (2.29)
  // ‖mean_velocity − the reference's mean over the same windows‖, both in the world frame (the
  // reference turned by the trunk yaw; for straight walking ‖mean_velocity − reference‖) [m/s]
  double error = 0.0;
  int samples = 0;  // after the first two steps of the segment
};

struct WalkMetrics {
  double min_cop_margin = 0.0;  // smallest signed distance of the CoP to the unshrunk sole edges
                                // over the single-support samples [m] (< 0: outside)
  double min_cop_margin_double_support = 0.0;  // the same in standing double support
  std::vector<SegmentMetrics> segments;
  double solve_us_median = 0.0, solve_us_p95 = 0.0, solve_us_max = 0.0;
  double solve_us_p99 = 0.0, solve_us_p99_9 = 0.0;  // the tail: bounded time per sample
  double qp_iterations_mean = 0.0;
  int qp_iterations_max = 0;
  int infeasible_samples = 0;
  // Realisability on the biped (realisability.hpp): samples whose legs cannot take the waist and
  // feet, of which those a leg cannot reach at all; the largest joint-range excess [rad]; when
  // and why the first one was not.
  int unrealisable_samples = 0, unreachable_samples = 0;
  double worst_limit_violation = 0.0;
  double first_unrealisable_time = std::nan("");
  std::string first_unrealisable_reason;
  int inaccurate_samples = 0;
  int steps = 0;  // touchdowns
  // The CoM got farther than its height from the support centre: the robot fell (the LIPM
  // diverged — no QP constraint stops that, §2.6), and the run stopped there.
  bool fell = false;
  double fall_time = std::nan("");
  // The run ended while the robot was falling: the capture point ξ = c + ċ/ω of the final
  // state (ω = √(g/h), (2.39)) lies outside the support — the soles, or in double support the
  // box spanning both — so no CoP inside it can stop the CoM. The signed distance [m] (< 0:
  // outside; NaN if the run stopped at a fall).
  bool falling_at_end = false;
  double final_capture_margin = std::nan("");
  /// Walked the whole scenario, every sample's hard constraints met.
  bool survived() const { return !fell && !falling_at_end && infeasible_samples == 0; }
};

struct WalkResult {
  std::vector<WalkSample> samples;
  std::vector<FootPose> footprints;  // every landing, in order (the initial stance first)
  WalkMetrics metrics;
  // controller.prepare_phases: the QP solvers built before the walk and its thread CPU time
  // [ms]; the solvers samples had to build (phases the preparation did not foresee).
  int solvers_prepared = 0, solvers_built_in_loop = 0;
  double prepare_ms = 0.0;
};

/// Runs the scenario; `on_sample` (if set) sees each sample as it is recorded (to stream it to a
/// file, to show progress).
WalkResult simulate_walk(const Scenario& scenario,
                         const std::function<void(const WalkSample&)>& on_sample = {});

/// The sample's velocity reference in the world frame (turned by the trunk yaw).
Eigen::Vector2d world_reference(const WalkSample& sample);

/// The two-step mean velocity (c(t) − c(t − 2τ)) / (2τ) at each sample, τ the step period;
/// NaN for the first 2τ.
std::vector<Eigen::Vector2d> two_step_mean_velocity(const WalkResult& result, double step_period);

}  // namespace stride::walking
