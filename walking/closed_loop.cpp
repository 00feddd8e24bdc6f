#include <stride/walking/closed_loop.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <stride/platform/stopwatch.hpp>
#include <stride/walking/orientation.hpp>
#include <stride/walking/percentile.hpp>
#include <stride/walking/realisability.hpp>
#include <stride/walking/three_mass_cop.hpp>
#include <stride/walking/vertical_motion.hpp>
#include <stride/walking/walking_mpc.hpp>

namespace stride::walking {

namespace {

int whole_samples(double duration, double T, const char* what) {
  const double n = duration / T;
  const long rounded = std::lround(n);
  if (std::abs(n - static_cast<double>(rounded)) > 1e-9 * std::max(1.0, n))
    throw ScenarioError(std::string(what) + ": " + std::to_string(duration) +
                        " s is not a whole number of samples of " + std::to_string(T) + " s");
  return static_cast<int>(rounded);
}

// One axis (c, ċ, c̈) under constant jerk for τ: the exact solution behind (2.36).
void advance_axis(double* axis, double jerk, double tau) {
  axis[0] += tau * axis[1] + tau * tau / 2 * axis[2] + tau * tau * tau / 6 * jerk;
  axis[1] += tau * axis[2] + tau * tau / 2 * jerk;
  axis[2] += tau * jerk;
}

FootState on_ground(const FootPose& pose) {
  FootState s;
  s.position << pose.position, 0.0;
  s.yaw = pose.yaw;
  return s;
}

// Signed distance of p to the edges of the sole at `pose` (positive inside).
double sole_margin(const FootPose& pose, const Eigen::Vector2d& p, double half_length,
                   double half_width) {
  const Eigen::Vector2d d = p - pose.position;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double along = c * d.x() + s * d.y(), across = -s * d.x() + c * d.y();
  return std::min(half_length - std::abs(along), half_width - std::abs(across));
}

// Signed distance of p to the edges of the support (positive inside): the stance sole, or in
// double support the box spanning both soles.
double support_margin(const Robot& robot, Support support, const FootPose& left, const FootPose& right,
                      const Eigen::Vector2d& p) {
  const double hl = 0.5 * robot.sole_length, hw = 0.5 * robot.sole_width;
  if (support != Support::Double) return sole_margin(support == Support::Left ? left : right, p, hl, hw);
  const FootPose middle{0.5 * (left.position + right.position), 0.5 * (left.yaw + right.yaw)};
  return sole_margin(middle, p, hl, hw + 0.5 * robot.feet_distance);
}

FootPose ground_pose(const FootState& foot) { return {foot.position.head<2>(), foot.yaw}; }

}  // namespace

Eigen::Vector2d world_reference(const WalkSample& s) {
  return rotate(s.trunk_yaw, s.reference.head<2>());
}

std::vector<Eigen::Vector2d> two_step_mean_velocity(const WalkResult& result, double step_period) {
  std::vector<Eigen::Vector2d> mean(result.samples.size(), Eigen::Vector2d::Constant(std::nan("")));
  if (result.samples.size() < 2) return mean;
  const double T = result.samples[1].t - result.samples[0].t;
  const long lag = std::lround(2 * step_period / T);
  for (std::size_t i = static_cast<std::size_t>(lag); i < result.samples.size(); ++i) {
    const auto& now = result.samples[i].com;
    const auto& then = result.samples[i - static_cast<std::size_t>(lag)].com;
    mean[i] = Eigen::Vector2d(now(0) - then(0), now(3) - then(3)) / (2 * step_period);
  }
  return mean;
}

WalkResult simulate_walk(const Scenario& scenario, const std::function<void(const WalkSample&)>& on_sample) {
  validate(scenario);
  const double T = scenario.horizon.sample_time;
  if (std::abs(scenario.gait.double_support - T) > 1e-9)
    throw ScenarioError("gait.double_support: must equal horizon.sample_time (" +
                        std::to_string(T) +
                        " s), so that no sample falls inside a double support (§2.5.1)");
  const int P = whole_samples(scenario.gait.single_support + scenario.gait.double_support, T,
                              "gait.single_support + gait.double_support");
  const int delay = whole_samples(scenario.gait.start_delay, T, "gait.start_delay");
  const int samples = whole_samples(scenario.duration, T, "duration");
  const double step_period = P * T;
  const Robot& robot = scenario.robot;

  WalkingMpc mpc(scenario);
  // Every scheme is judged with the CoM offset the CoM polygons assume (§3.2's fixed offset).
  std::optional<robot::ReachableSet> loaded;  // only if the MPC has none
  const robot::ReachableSet& reachable =
      mpc.reachable_set() ? *mpc.reachable_set()
                          : loaded.emplace(robot::load_reachable_set(scenario.reachability.reachable_set_file()));
  const bool toes = scenario.reachability.uses_toes();
  const RealisabilityCheck realisability(robot::Biped(), robot, reachable.com_offset, toes);
  // (3.12): φ_t = K z⁺ for the support foot, z⁺ its CoP beyond the toe joint; the rear foot
  // keeps its last angle at lift-off.
  const double toe_gain = toes ? reachable.toe_angle / mpc.max_cop_beyond_toe() : 0.0;
  double support_toe = 0.0;  // the support foot's toe angle at the previous sample
  double lifted_toe = 0.0;   // the foot in the air's angle at its lift-off
  GaitSchedule gait(P, scenario.gait.first_step_right ? Support::Left : Support::Right, delay,
                    scenario.gait.steps_before_stop);
  MpcMeasurement in;
  in.left.position = {0.0, 0.5 * robot.feet_distance};
  in.right.position = {0.0, -0.5 * robot.feet_distance};
  SwingFootTrajectory swing;
  const int N = scenario.horizon.samples;
  std::vector<PreviewStage> preview(static_cast<std::size_t>(N));
  std::vector<int> step_of_sample(static_cast<std::size_t>(N) + 1);  // previewed step, −1: current
  OrientationInput yaw_input;
  yaw_input.sample_time = T;
  yaw_input.samples = N;
  yaw_input.limits = {robot.max_trunk_foot_yaw, robot.max_trunk_foot_yaw_rate,
                      robot.max_trunk_foot_yaw_accel, robot.max_feet_yaw};
  in.trunk_yaw.setZero(N);
  in.support_yaw.setZero(N);
  double landing_yaw = 0.0;            // of the first previewed landing
  const int history = 2 * P;           // samples of two steps
  in.com_history.setZero(2, history);  // at rest at the origin before t = 0
  double trunk_yaw = 0.0, trunk_yaw_rate = 0.0, trunk_yaw_acceleration = 0.0;

  WalkResult result;
  result.samples.reserve(static_cast<std::size_t>(samples));
  result.footprints = {in.left, in.right};
  // A push at t = 0 acts on the initial state (the later ones at their instants, below).
  for (const Push& push : scenario.pushes)
    if (push.time == 0.0) {
      in.com(1) += push.dvx;
      in.com(4) += push.dvy;
    }
  if (scenario.controller.prepare_phases) {
    // The references as the loop below reads them: at t = i·T, and at t + T for the gait.
    std::vector<WalkingMpc::SampleAhead> references(static_cast<std::size_t>(samples));
    for (int i = 0; i < samples; ++i) {
      const double t = i * T;
      const ReferenceSegment& ref = scenario.reference_at(t);
      references[static_cast<std::size_t>(i)] = {{ref.vx, ref.vy, ref.wz}, scenario.reference_at(t + T).is_zero()};
    }
    const double start = platform::thread_cpu_us();
    result.solvers_prepared = mpc.prepare(gait, in, references);
    result.prepare_ms = 1e-3 * (platform::thread_cpu_us() - start);
  }
  for (int i = 0; i < samples; ++i) {
    const double t = i * T;
    const ReferenceSegment& ref = scenario.reference_at(t);
    in.velocity_reference << ref.vx, ref.vy;  // trunk frame
    in.yaw_rate_reference = ref.wz;
    const Support support = gait.current_support();

    // Yaws over the preview first (§2.4, §2.8.5), so that the translational QP stays linear:
    // the supports the gait previews become the planner's steps.
    gait.preview(ref.is_zero(), preview);
    const FootPose& now_pose = support == Support::Right ? in.right : in.left;
    yaw_input.trunk_yaw = trunk_yaw;
    yaw_input.trunk_yaw_rate = trunk_yaw_rate;
    yaw_input.trunk_yaw_acceleration = trunk_yaw_acceleration;
    yaw_input.reference_yaw_rate = ref.wz;
    yaw_input.support_foot = support == Support::Right ? Foot::Right : Foot::Left;
    yaw_input.support_foot_yaw =
        support == Support::Double ? 0.5 * (in.left.yaw + in.right.yaw) : now_pose.yaw;
    yaw_input.other_foot_yaw.reset();  // standing: both feet are the "support" above
    if (support != Support::Double)    // the swing foot: in the air, or lifting off now
      yaw_input.other_foot_yaw = gait.sample_in_support() > 0 ? swing.at(t).yaw
                                 : support == Support::Right  ? in.left.yaw
                                                              : in.right.yaw;
    yaw_input.steps.clear();
    bool standing_after = false;
    for (int k = 0; k < N; ++k) {
      const PreviewStage& p = preview[static_cast<std::size_t>(k)];
      if (p.transition != Transition::None && !yaw_input.steps.empty())
        yaw_input.steps.back().last_sample = k;
      if (p.transition == Transition::StopWalking) standing_after = true;
      if (p.transition != Transition::None && p.next_support != Support::Double)
        yaw_input.steps.push_back(
            {k + 1, k + P, p.next_support == Support::Right ? Foot::Right : Foot::Left});
      step_of_sample[static_cast<std::size_t>(k) + 1] =
          standing_after ? -2 : static_cast<int>(yaw_input.steps.size()) - 1;
    }
    const OrientationPlan plan = plan_orientations(yaw_input);
    for (int k = 0; k < N; ++k) {
      const int step = step_of_sample[static_cast<std::size_t>(k) + 1];
      const Transition first = preview[0].transition;
      in.trunk_yaw(k) = plan.trunk_yaw(k + 1);
      in.support_yaw(k) = step == -1 ? yaw_input.support_foot_yaw
                          : step == -2
                              ? (k > 0 ? in.support_yaw(k - 1) : yaw_input.support_foot_yaw)
                          : step == 0 && first == Transition::Landed
                              ? (support == Support::Left ? in.right.yaw : in.left.yaw)  // landed
                              : plan.support_foot_yaw[static_cast<std::size_t>(step)];
    }
    landing_yaw = plan.support_foot_yaw.empty() ? now_pose.yaw : plan.support_foot_yaw[0];
    const bool walking = support != Support::Double;
    const Support air = walking ? other(support) : Support::Double;
    FootPose& air_pose = air == Support::Left ? in.left : in.right;
    const int j = gait.sample_in_support();
    const FootState in_air = walking && j > 0 ? swing.at(t) : on_ground(air_pose);
    in.foot_in_air = in_air.position.head<2>();
    in.foot_in_air_velocity = in_air.velocity.head<2>();
    in.foot_in_air_acceleration = in_air.acceleration.head<2>();

    const MpcSolution& sol = mpc.step(gait, in);

    WalkSample s;
    s.t = t;
    s.support = support;
    s.com = in.com;
    // The CoP of the cart-table relation (3.1) with the height of this sample (§3.1).
    const HeightState height = com_height_at(gait, scenario.vertical, robot.com_height, T);
    const double ratio = height.position / (robot.gravity + height.acceleration);
    s.com_height = height.position;
    s.com_height_rate = height.velocity;
    s.com_height_acceleration = height.acceleration;
    s.cop << in.com(0) - ratio * in.com(2), in.com(3) - ratio * in.com(5);
    s.left = on_ground(in.left);
    s.right = on_ground(in.right);
    const double rear_toe = support_toe;
    support_toe = 0.0;
    if (toes && walking) {
      const FootPose& foot = support == Support::Left ? in.left : in.right;
      const double beyond = rotate(-foot.yaw, s.cop - foot.position).x() - mpc.toe_joint();
      support_toe = std::clamp(toe_gain * beyond, 0.0, reachable.toe_angle);
      (support == Support::Left ? s.left : s.right).toe_angle = support_toe;
    }
    s.reference << ref.vx, ref.vy, ref.wz;
    s.trunk_yaw = trunk_yaw;
    s.trunk_yaw_rate = trunk_yaw_rate;
    s.trunk_yaw_acceleration = trunk_yaw_acceleration;
    s.qp_iterations = sol.qp_iterations;
    s.qp_variables = sol.qp_variables;
    s.qp_constraints = sol.qp_constraints;
    s.solve_us = sol.build_us + sol.solve_us;
    s.qp_us = sol.solve_us;
    s.infeasible = sol.infeasible;
    s.inaccurate = sol.inaccurate;

    // The foot in the air: towards the planned landing, or aligned with the support to stop.
    if (walking && j < P - 1) {
      const FootPose& stance = support == Support::Left ? in.left : in.right;
      Eigen::Vector2d target = sol.landing;
      if (gait.last_support()) {
        const double side = support == Support::Right ? 1.0 : -1.0;
        const double c = std::cos(stance.yaw), sn = std::sin(stance.yaw);
        target = stance.position + side * robot.feet_distance * Eigen::Vector2d(-sn, c);
      }
      s.planned_landing = target;
      const double touchdown = t + (P - 1 - j) * T;
      const double target_yaw = gait.last_support() ? stance.yaw : landing_yaw;
      if (j == 0)
        swing.start(on_ground(air_pose), t, target, target_yaw, touchdown);
      else
        swing.replan(t, target, target_yaw, touchdown);
      (air == Support::Left ? s.left : s.right) = swing.at(t);
      // Lifting off (DS⁺) and one sample later the foot keeps the angle its CoP gave it (the
      // MPC's lift-off rows hold at both samples); then it turns flat by one sample before
      // touchdown, along the quintic with zero rate and acceleration at both ends.
      if (j == 0) lifted_toe = rear_toe;
      FootState& lifted = air == Support::Left ? s.left : s.right;
      const double flat_from = (P - 2 - std::max(j, 1)) * T, relax = (P - 3) * T;  // time left, span
      // 1 at j ≤ 1, 0 from P − 2 on (with P ≤ 3 the foot lands at j = 1 or 2: it stays turned at j ≤ 1)
      const double u = relax > 0.0 ? std::clamp(flat_from / relax, 0.0, 1.0) : (j <= 1 ? 1.0 : 0.0);
      const double smooth = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
      lifted.toe_angle = lifted_toe * smooth;
      if (j >= 1 && u > 0.0 && u < 1.0) {
        lifted.toe_rate = -lifted_toe * 30.0 * u * u * (1.0 - u) * (1.0 - u) / relax;
        lifted.toe_acceleration = lifted_toe * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (relax * relax);
      }
    }
    if (scenario.three_mass.enabled) {  // the CoP the MPC constrains: the three masses' (3.34)
      const ThreeMassSection& m = scenario.three_mass;
      Particles q;
      q.position[0] << s.com(0), s.com(3), s.com_height;
      q.acceleration[0] << s.com(2), s.com(5), s.com_height_acceleration;
      const FootState* feet[2] = {&s.left, &s.right};
      for (int leg = 0; leg < 2; ++leg) {
        q.position[1 + leg] = feet[leg]->position + Eigen::Vector3d(0.0, 0.0, m.leg_height);
        q.acceleration[1 + leg] = feet[leg]->acceleration;
      }
      s.cop = three_mass_cop({m.waist_mass, m.leg_mass, m.leg_mass, m.leg_height}, q, robot.gravity);
    }
    record_realisability(realisability, s, result.metrics);
    result.samples.push_back(s);
    if (on_sample) on_sample(s);

    // The plant over [t, t + T]: exact under constant jerk, pushes at their instants.
    double now = t;
    for (const Push& push : scenario.pushes)
      if (push.time > t && push.time <= t + T) {
        advance_axis(in.com.data(), sol.jerk(0), push.time - now);
        advance_axis(in.com.data() + 3, sol.jerk(1), push.time - now);
        in.com(1) += push.dvx;
        in.com(4) += push.dvy;
        now = push.time;
      }
    advance_axis(in.com.data(), sol.jerk(0), t + T - now);
    advance_axis(in.com.data() + 3, sol.jerk(1), t + T - now);

    const Eigen::Vector2d support_centre =
        support == Support::Left    ? in.left.position
        : support == Support::Right ? in.right.position
                                    : Eigen::Vector2d(0.5 * (in.left.position + in.right.position));
    if ((Eigen::Vector2d(in.com(0), in.com(3)) - support_centre).norm() > robot.com_height) {
      result.metrics.fell = true;
      result.metrics.fall_time = t + T;
      break;
    }

    for (int q = 0; q + 1 < history; ++q) in.com_history.col(q) = in.com_history.col(q + 1);
    in.com_history.col(history - 1) << s.com(0), s.com(3);  // sample i becomes the past
    trunk_yaw = plan.trunk_yaw(1);
    trunk_yaw_rate = plan.trunk_yaw_rate(1);
    trunk_yaw_acceleration = plan.trunk_yaw_acceleration(1);

    const ReferenceSegment& next_ref = scenario.reference_at(t + T);
    gait.advance(next_ref.is_zero());
    if (gait.current_support() != Support::Double && gait.sample_in_support() == P - 1) {
      // Touchdown of the foot in the air at t + T.
      FootPose& landed = other(gait.current_support()) == Support::Left ? in.left : in.right;
      landed.position = swing.landing();
      landed.yaw = swing.landing_yaw();
      result.footprints.push_back(landed);
      ++result.metrics.steps;
    }
  }

  // Metrics.
  WalkMetrics& m = result.metrics;
  if (!m.fell && !result.samples.empty()) {
    const double omega = std::sqrt(robot.gravity / robot.com_height);
    const Eigen::Vector2d capture(in.com(0) + in.com(1) / omega, in.com(3) + in.com(4) / omega);
    m.final_capture_margin = support_margin(robot, result.samples.back().support, in.left, in.right, capture);
    m.falling_at_end = m.final_capture_margin < 0.0;
  }
  m.min_cop_margin = m.min_cop_margin_double_support = std::numeric_limits<double>::infinity();
  std::vector<double> times;
  double iterations = 0.0;
  for (const WalkSample& s : result.samples) {
    const double margin = support_margin(robot, s.support, ground_pose(s.left), ground_pose(s.right), s.cop);
    double& least = s.support == Support::Double ? m.min_cop_margin_double_support : m.min_cop_margin;
    least = std::min(least, margin);
    times.push_back(s.solve_us);
    iterations += s.qp_iterations;
    m.qp_iterations_max = std::max(m.qp_iterations_max, s.qp_iterations);
    m.infeasible_samples += s.infeasible ? 1 : 0;
    m.inaccurate_samples += s.inaccurate ? 1 : 0;
  }
  m.solve_us_median = percentile(times, 0.5);
  m.solve_us_p95 = percentile(times, 0.95);
  m.solve_us_p99 = percentile(times, 0.99);
  m.solve_us_p99_9 = percentile(times, 0.999);
  m.solve_us_max = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
  m.qp_iterations_mean =
      result.samples.empty() ? 0.0 : iterations / static_cast<double>(result.samples.size());

  // The two-step mean velocity against the reference over the same window, both in the world
  // frame (the reference turned by the trunk's yaw; for straight walking just the reference).
  const std::vector<Eigen::Vector2d> mean = two_step_mean_velocity(result, step_period);
  const std::size_t lag = static_cast<std::size_t>(std::lround(2 * step_period / T));
  std::vector<Eigen::Vector2d> window_reference(result.samples.size(), Eigen::Vector2d::Zero());
  for (std::size_t i = lag; i < result.samples.size(); ++i) {
    for (std::size_t q = i - lag; q < i; ++q)
      window_reference[i] += world_reference(result.samples[q]);
    window_reference[i] /= static_cast<double>(lag);
  }
  for (std::size_t r = 0; r < scenario.references.size(); ++r) {
    SegmentMetrics seg;
    seg.start = scenario.references[r].start;
    seg.end =
        r + 1 < scenario.references.size() ? scenario.references[r + 1].start : scenario.duration;
    seg.reference << scenario.references[r].vx, scenario.references[r].vy;
    Eigen::Vector2d reference_mean = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < result.samples.size(); ++i) {
      const double t = result.samples[i].t;
      if (t >= seg.start + 2 * step_period && t < seg.end && std::isfinite(mean[i].x())) {
        seg.mean_velocity += mean[i];
        reference_mean += window_reference[i];
        ++seg.samples;
      }
    }
    if (seg.samples > 0) seg.mean_velocity /= seg.samples, reference_mean /= seg.samples;
    seg.error = seg.samples > 0 ? (seg.mean_velocity - reference_mean).norm() : std::nan("");
    m.segments.push_back(seg);
  }
  result.solvers_built_in_loop = mpc.solvers_built_in_steps();
  return result;
}

}  // namespace stride::walking
