#pragma once
// The multibody truth of a walk (issue 17, appendix C): what the biped of robot/biped.hpp
// needs to move as a walk's plan says. Along the plan in continuous time (walk_plan.hpp), at
// the middle of every interval of `sample_time` (a tenth of the control period by default):
//  - the configuration: the waist upright, turned by the trunk yaw and placed under the planned
//    CoM at the fixed offset of the point-mass model (§3.2's assumption, realisability.hpp), the
//    feet at their planned poses turned about their toes, the legs by IK; the joints' rates and
//    accelerations by central differences of the IK in time (five points, step
//    `difference_step`), the waist's and toes' from the plan;
//  - from MuJoCo's inverse dynamics (robot/inverse_dynamics.hpp) the ground's wrench, the true
//    CoP, its split between the feet (robot/wrench_split.hpp) and the joint torques;
//  - the CoP of the rigid-body formula (3.32) from the bodies' own motions, as a check of the
//    inverse dynamics (independent of it: the bodies' CoM accelerations and angular-momentum
//    rates by the same differences of the kinematics):
//      z^x = Σ_k [m_k (c̈_k^z + g) c_k^x − m_k c_k^z c̈_k^x − L̇_k^y] / Σ_k m_k (c̈_k^z + g),
//      z^y = Σ_k [m_k (c̈_k^z + g) c_k^y − m_k c_k^z c̈_k^y + L̇_k^x] / Σ_k m_k (c̈_k^z + g),
//    with g > 0 and L̇_k = I_k ω̇_k + ω_k × I_k ω_k (world frame); (3.32) prints both moment
//    terms with +, and drops the gyroscopic one under its symmetric-body assumption;
//  - the point mass's CoP z = c − (c^z − s) c̈ / (c̈^z + g) (3.1), the plan's own prediction, s the height of
//    the support's surface (0 on flat ground).
// The energy criteria of §3.4 integrate over the walk by the midpoint rule:
//   (3.24) ∫ Σ_j τ_j² dt,  (3.25) ∫ Σ_j |τ_j q̇_j| dt, j over the 14 actuated joints.
#include <array>
#include <vector>

#include <Eigen/Core>

#include <stride/robot/biped.hpp>
#include <stride/robot/inverse_dynamics.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct TruthSettings {
  double sample_time = 0.0;        // [s], must divide the walk's control period; 0: a tenth of it
  double difference_step = 1e-3;   // h of the central differences [s]
};

struct TruthSample {
  double t = 0.0;
  bool reachable = true;  // both legs reach their feet (joint ranges may be exceeded)
  std::array<robot::FootContact, 2> contacts = {robot::FootContact::None, robot::FootContact::None};
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();         // of the inverse dynamics [m]
  Eigen::Vector2d cop_bodies = Eigen::Vector2d::Zero();  // of (3.32), the bodies' motions [m]
  Eigen::Vector2d cop_plan = Eigen::Vector2d::Zero();    // of the point mass (3.1) [m]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();         // the multibody's CoM [m]
  Eigen::Vector3d com_plan = Eigen::Vector3d::Zero();    // the plan's [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();       // the ground's total force [N]
  std::array<robot::FootWrench, 2> feet;                 // left, right
  // Single support: the signed distance of the true CoP to the edges of the foot's contact
  // rectangle (the sole, or the toe segment with the heel up) [m]; NaN in double support.
  double margin = std::nan("");
  bool supported = true;  // the feet can transmit the wrench (wrench_split.hpp)
  robot::JointVector torques = robot::JointVector::Zero(), rates = robot::JointVector::Zero();
};

struct TruthSummary {
  int samples = 0, unreachable_samples = 0, unsupported_samples = 0;
  double torque_squared = std::nan("");  // (3.24) [N² m² s]; NaN if a sample is unreachable
  double joint_work = std::nan("");      // (3.25) [J]; likewise
  double cop_error_mean = std::nan(""), cop_error_max = std::nan("");  // ‖cop − cop_plan‖ [m], NaN if none
  double cop_formula_error_max = 0.0;                // ‖cop − cop_bodies‖ [m]
  double com_error_max = 0.0;                        // ‖com − com_plan‖ [m]
  double min_margin = std::nan("");                  // over single support [m]
  double max_torque = 0.0;                           // max |τ_j| [N m]
  double root_residual_max = 0.0;  // of InverseDynamicsResult::root_residual [N, N m]
};

struct MultibodyTruth {
  std::vector<TruthSample> samples;
  TruthSummary summary;
};

/// The truth of `walk` (control samples `control_sample_time` apart) with the waist at the
/// planned CoM minus `com_offset` (waist frame). Throws std::invalid_argument for settings that
/// do not fit the walk (sample_time not dividing the control period, a step that is not small
/// against it) or a walk of fewer than two samples.
MultibodyTruth multibody_truth(const WalkResult& walk, double control_sample_time, double gravity,
                               const Eigen::Vector3d& com_offset, robot::Biped& biped,
                               const TruthSettings& settings = {});

/// The truth of a walk of `scenario` on the shipped biped, with the CoM offset of the
/// scenario's reachable set (the one its realisability check uses).
MultibodyTruth multibody_truth(const WalkResult& walk, const Scenario& scenario);

}  // namespace stride::walking
