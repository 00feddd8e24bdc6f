#include <stride/walking/multibody_truth.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include <stride/robot/reachable_set.hpp>
#include <stride/walking/walk_plan.hpp>

namespace stride::walking {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr int kStencil = 5;  // points t + (k − 2) h
constexpr double kFirst[kStencil] = {1.0 / 12.0, -8.0 / 12.0, 0.0, 8.0 / 12.0, -1.0 / 12.0};       // · 1/h
constexpr double kSecond[kStencil] = {-1.0 / 12.0, 16.0 / 12.0, -30.0 / 12.0, 16.0 / 12.0, -1.0 / 12.0};  // · 1/h²

Vector3d vee(const Matrix3d& m) { return 0.5 * Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)); }

struct Configured {
  robot::BipedConfiguration configuration;
  bool reachable = true;
};

// The configuration the plan asks for at one instant.
Configured configure(const PlanPoint& p, const Vector3d& com_offset, const robot::Biped& biped) {
  Configured c;
  robot::Pose& waist = c.configuration.waist;
  waist.rotation = Eigen::AngleAxisd(p.trunk_yaw, Vector3d::UnitZ()).toRotationMatrix();
  waist.position = p.com - waist.rotation * com_offset;
  for (robot::Side side : {robot::Side::Left, robot::Side::Right}) {
    const FootState& foot = side == robot::Side::Left ? p.left : p.right;
    const robot::LegGeometry& leg = biped.leg(side);
    const robot::LegIk ik =
        biped.leg_ik(side, waist, robot::foot_ankle_pose(leg, foot.position, foot.yaw, foot.toe_angle));
    c.reachable &= ik.status != robot::IkStatus::Unreachable;
    (side == robot::Side::Left ? c.configuration.left : c.configuration.right) = ik.q;
    (side == robot::Side::Left ? c.configuration.left_toe : c.configuration.right_toe) = foot.toe_angle;
  }
  return c;
}

robot::FootContact contact_of(bool on_ground, const FootState& foot) {
  if (!on_ground) return robot::FootContact::None;
  return foot.toe_angle > 0.0 ? robot::FootContact::Toe : robot::FootContact::Sole;
}

}  // namespace

MultibodyTruth multibody_truth(const WalkResult& walk, double control_sample_time, double gravity,
                               const Vector3d& com_offset, robot::Biped& biped, const TruthSettings& settings) {
  const double dt = settings.sample_time > 0.0 ? settings.sample_time : 0.1 * control_sample_time;
  const double h = settings.difference_step;
  const double per_control = control_sample_time / dt;
  if (!(dt > 0.0) || !(settings.sample_time >= 0.0) || std::abs(per_control - std::round(per_control)) > 1e-9 * per_control)
    throw std::invalid_argument("multibody truth: sample_time " + std::to_string(dt) +
                                " s does not divide the control period " + std::to_string(control_sample_time) + " s");
  if (!(h > 0.0) || 4.0 * h >= dt)
    throw std::invalid_argument("multibody truth: difference_step " + std::to_string(h) +
                                " s must be positive and under a quarter of sample_time");
  const WalkPlan plan(walk.samples, control_sample_time);
  const int count = static_cast<int>(std::lround((plan.end_time() - plan.start_time()) / dt));

  MultibodyTruth truth;
  truth.samples.reserve(static_cast<std::size_t>(count));
  TruthSummary& sum = truth.summary;
  robot::InverseDynamics dynamics;
  const int bodies = biped.body_count();
  std::vector<std::array<robot::Pose, kStencil>> frames(static_cast<std::size_t>(bodies));
  double torque_squared = 0.0, joint_work = 0.0, cop_error = 0.0, cop_error_max = 0.0;
  for (int j = 0; j < count; ++j) {
    TruthSample s;
    s.t = plan.start_time() + (j + 0.5) * dt;
    const PlanPoint p = plan.at(s.t);

    // The configurations of the stencil, and each body's inertial frame at them.
    std::array<Configured, kStencil> at;
    for (int k = 0; k < kStencil; ++k) {
      at[k] = configure(k == 2 ? p : plan.at(s.t + (k - 2) * h), com_offset, biped);
      s.reachable &= at[k].reachable;
      biped.set_configuration(at[k].configuration);
      for (int b = 1; b < bodies; ++b) frames[static_cast<std::size_t>(b)][k] = biped.body_inertial_frame(b);
    }
    s.com_plan = p.com;
    const double lift = 1.0 / (p.com_acceleration.z() + gravity);
    const double surface = p.left_on_ground ? p.left.position.z() : p.right.position.z();  // under the support
    s.cop_plan = p.com.head<2>() - (p.com.z() - surface) * lift * p.com_acceleration.head<2>();
    s.contacts = {contact_of(p.left_on_ground, p.left), contact_of(p.right_on_ground, p.right)};
    ++sum.samples;
    if (!s.reachable) {
      ++sum.unreachable_samples;
      truth.samples.push_back(s);
      continue;
    }

    // Rates: the joints' by differences, the waist's and toes' from the plan
    // (v = ċ − ω × r, a = c̈ − ω̇ × r − ω × (ω × r), r = R offset, ω = ψ̇ ẑ).
    robot::BipedRates velocity, acceleration;
    for (int k = 0; k < kStencil; ++k) {
      const robot::BipedConfiguration& q = at[k].configuration;
      velocity.left += kFirst[k] / h * q.left, velocity.right += kFirst[k] / h * q.right;
      acceleration.left += kSecond[k] / (h * h) * q.left, acceleration.right += kSecond[k] / (h * h) * q.right;
    }
    const robot::BipedConfiguration& q = at[2].configuration;
    const Vector3d r = q.waist.rotation * com_offset;
    const Vector3d omega = p.trunk_yaw_rate * Vector3d::UnitZ(), omega_dot = p.trunk_yaw_acceleration * Vector3d::UnitZ();
    velocity.waist_linear = p.com_velocity - omega.cross(r);
    velocity.waist_angular = omega;
    acceleration.waist_linear = p.com_acceleration - omega_dot.cross(r) - omega.cross(omega.cross(r));
    acceleration.waist_angular = omega_dot;
    velocity.left_toe = p.left.toe_rate, velocity.right_toe = p.right.toe_rate;
    acceleration.left_toe = p.left.toe_acceleration, acceleration.right_toe = p.right.toe_acceleration;

    biped.set_motion(q, velocity, acceleration);
    s.com = biped.com();
    if (s.contacts[0] == robot::FootContact::None && s.contacts[1] == robot::FootContact::None)
      throw std::invalid_argument("multibody truth: no foot is on the ground at t = " + std::to_string(s.t));
    const robot::InverseDynamicsResult& id = dynamics.compute(biped, s.contacts);
    s.cop = id.cop;
    s.force = id.force;
    s.feet = {id.feet[0].wrench, id.feet[1].wrench};
    s.supported = id.supported;
    s.torques = id.torques;
    s.rates = id.rates;
    if ((s.contacts[0] == robot::FootContact::None) != (s.contacts[1] == robot::FootContact::None))
      s.margin = id.feet[s.contacts[0] == robot::FootContact::None ? 1 : 0].margin;

    // (3.32) from the bodies' own motions: CoM accelerations and angular-momentum rates.
    const double ground = id.feet[s.contacts[0] == robot::FootContact::None ? 1 : 0].patch.origin.z();
    double vertical = 0.0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    for (int b = 1; b < bodies; ++b) {
      const auto& f = frames[static_cast<std::size_t>(b)];
      Vector3d c_dd = Vector3d::Zero();
      Matrix3d R_d = Matrix3d::Zero(), R_dd = Matrix3d::Zero();
      for (int k = 0; k < kStencil; ++k) {
        c_dd += kSecond[k] / (h * h) * f[k].position;
        R_d += kFirst[k] / h * f[k].rotation;
        R_dd += kSecond[k] / (h * h) * f[k].rotation;
      }
      const Matrix3d& R = f[2].rotation;
      const Vector3d w = vee(R_d * R.transpose()), w_d = vee(R_dd * R.transpose());  // Ṙ Rᵀ = [ω]×
      const Matrix3d I = R * biped.body_inertia(b).asDiagonal() * R.transpose();
      const Vector3d L_d = I * w_d + w.cross(I * w);
      const double m = biped.body_mass(b), lifted = m * (c_dd.z() + gravity);
      const Vector3d& c = f[2].position;
      vertical += lifted;
      moment.x() += lifted * c.x() - m * (c.z() - ground) * c_dd.x() - L_d.y();
      moment.y() += lifted * c.y() - m * (c.z() - ground) * c_dd.y() + L_d.x();
    }
    s.cop_bodies = moment / vertical;

    const double error = (s.cop - s.cop_plan).norm();  // NaN without upward force: it stays NaN
    cop_error += error;
    cop_error_max = std::isnan(error) || std::isnan(cop_error_max) ? std::nan("") : std::max(cop_error_max, error);
    sum.cop_formula_error_max = std::max(sum.cop_formula_error_max, (s.cop - s.cop_bodies).norm());
    sum.com_error_max = std::max(sum.com_error_max, (s.com - s.com_plan).norm());
    if (std::isfinite(s.margin) && !(sum.min_margin <= s.margin)) sum.min_margin = s.margin;
    sum.unsupported_samples += s.supported ? 0 : 1;
    sum.max_torque = std::max(sum.max_torque, s.torques.cwiseAbs().maxCoeff());
    sum.root_residual_max = std::max(sum.root_residual_max, id.root_residual);
    torque_squared += s.torques.squaredNorm() * dt;
    joint_work += s.torques.cwiseProduct(s.rates).cwiseAbs().sum() * dt;
    truth.samples.push_back(s);
  }
  const int computed = sum.samples - sum.unreachable_samples;
  if (computed > 0) sum.cop_error_mean = cop_error / computed, sum.cop_error_max = cop_error_max;
  if (sum.unreachable_samples == 0) {
    sum.torque_squared = torque_squared;
    sum.joint_work = joint_work;
  }
  return truth;
}

MultibodyTruth multibody_truth(const WalkResult& walk, const Scenario& scenario) {
  robot::Biped biped;
  return multibody_truth(walk, scenario.horizon.sample_time, scenario.robot.gravity,
                         robot::load_reachable_set(scenario.reachability.reachable_set_file()).com_offset, biped);
}

}  // namespace stride::walking
