#include <stride/walking/walking_mpc.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <stride/integrators/exact_lti.hpp>
#include <stride/platform/stopwatch.hpp>
#include <stride/walking/vertical_motion.hpp>

namespace stride::walking {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

models::LipmWalking model_of(const Scenario& s, bool varying_height) {
  models::LipmWalking m;
  m.com_height = s.robot.com_height;
  m.gravity = s.robot.gravity;
  m.sample_time = s.horizon.sample_time;
  m.velocity_weight = s.weights.velocity;
  m.jerk_weight = s.weights.jerk;
  m.cop_weight = s.controller.cop_mode == CopMode::FootCentres ? s.controller.baseline_cop_weight
                                                               : s.weights.cop_centring;
  m.set_polygon(s.robot.foot_polygon);
  m.varying_height = varying_height || s.vertical.enabled;
  return m;
}

}  // namespace

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

WalkingMpc::WalkingMpc(const Scenario& scenario, bool varying_height)
    : scenario_(scenario),
      model_(model_of(scenario, varying_height)),
      N_(scenario.horizon.samples),
      qp_(scenario.horizon.samples, models::LipmWalking::nx, models::LipmWalking::nu,
          models::LipmWalking::nh),
      condenser_(scenario.horizon.samples, models::LipmWalking::nx, models::LipmWalking::nu,
                 models::LipmWalking::nh) {
  if (scenario.reachability.constraints != FeasibilityScheme::FootPolygon) {
    const std::filesystem::path file = scenario.reachability.reachable_set_file();
    reachable_ = robot::load_reachable_set(file);
    if (reachable_->options.faces > models::LipmWalking::max_com_faces)
      throw ScenarioError("reachability.reachable_set: " + file.string() + " has " +
                          std::to_string(reachable_->options.faces) + " faces, the walking MPC at most " +
                          std::to_string(models::LipmWalking::max_com_faces));
    for (int j = 0; j < reachable_->options.faces; ++j) {
      const Eigen::Vector2d n = robot::reachable_face_normal(j, reachable_->options.faces);
      model_.com_normals[static_cast<std::size_t>(j)] = {n.x(), n.y()};
    }
    // Of (2.62) only the edges facing the support foot stay (their outward normal points to it):
    // they keep the feet from crossing; (3.8)–(3.9) take over the reach.
    for (std::size_t j = 0; j < inner_edge_.size(); ++j) inner_edge_[j] = model_.polygon_normals[j][1] > 0.0;
    // (3.12): φ_t = K z⁺, the toe angle reaching the on-toe polygons' angle when the CoP reaches
    // the sole's shrunk front edge.
    toe_joint_ = reachable_->toe_joint;
    max_cop_beyond_toe_ = 0.5 * scenario.robot.sole_length - scenario.robot.cop_margin - toe_joint_;
    if (scenario.reachability.uses_toes() && max_cop_beyond_toe_ <= 0.0)
      throw ScenarioError("reachability.constraints: com_polyhedron_toes needs room for the CoP beyond the toe joint (" +
                          std::to_string(toe_joint_) + " m ahead of the sole centre), but robot.sole_length / 2 - "
                          "robot.cop_margin leaves none");
  }
  if (scenario.weights.mean_velocity > 0.0) {
    // (2.29), (2.48): (c_e − c_{e−s}) / (2 τ_step) − ċ_ref, s the samples of two steps, for
    // windows ending at every sample e = 1..N of the horizon; those starting before now take
    // the measured past positions (MpcMeasurement::com_history). E of (2.48) keeps only the
    // windows inside the horizon (e > s): every plan then meets the mean velocity only later in
    // its horizon, and in closed loop the walk settles at 0.70 of a 0.1 m/s lateral reference
    // (measured); with the past windows it reaches 1.00. A cost over two stages, added to the
    // condensed QP (Condenser::add_state_least_squares).
    two_steps_ = 2 * (scenario.gait.single_support + scenario.gait.double_support);
    const int s = static_cast<int>(std::lround(two_steps_ / scenario.horizon.sample_time));
    if (N_ <= s)
      throw ScenarioError(
          "weights.mean_velocity: the two-step mean velocity (2.29) needs a horizon longer "
          "than two steps (horizon.samples > " +
          std::to_string(s) + ", §2.3.2 uses 4 steps)");
    mean_velocity_lag_ = s;
    for (int end = 1; end <= N_; ++end)
      for (int axis = 0; axis < 2; ++axis) {
        const int row = 2 * (end - 1) + axis;
        mean_velocity_terms_.push_back({row, end, 3 * axis, 1.0 / two_steps_});
        if (end - s >= 0)
          mean_velocity_terms_.push_back({row, end - s, 3 * axis, -1.0 / two_steps_});
      }
    mean_velocity_target_.setZero(2 * N_);
  }
  constexpr int nx = models::LipmWalking::nx, nu = models::LipmWalking::nu,
                np = models::LipmWalking::np, nh = models::LipmWalking::nh;
  ocp::Problem<models::LipmWalking> problem(model_, N_, scenario.horizon.sample_time);
  // Interpreted stage functions: the model's constants (polygon, h, T) differ per scenario,
  // and the linear functions are cheap to interpret.
  transcription_ = transcription::make_multiple_shooting(
      problem, std::shared_ptr<integrators::Integrator>(integrators::make_exact_lti(model_)),
      codegen::Backend::Interpreter);
  preview_.resize(static_cast<std::size_t>(N_));
  w_ = Eigen::VectorXd::Zero(transcription_->n_variables());
  plan_ = previous_plan_ = w_;
  x0_.setZero(nx);
  parameters_.setZero(np);
  height_.setConstant(N_, scenario.robot.com_height);  // chapter 2's constant height
  sample_height_.setConstant(N_ + 2, scenario.robot.com_height);
  sample_acceleration_.setZero(N_ + 2);
  height_acceleration_.setZero(N_);
  stage_reference_.setZero(2, N_);
  stage_parameters_.setZero(np, N_);
  if (scenario.three_mass.enabled) {
    steps_.assign(static_cast<std::size_t>(N_), Eigen::Vector2d::Zero());
    step_free_.assign(static_cast<std::size_t>(N_), 0);
    leg_terms_.resize(static_cast<std::size_t>(N_));
    support_yaw_.assign(static_cast<std::size_t>(N_), 0.0);
    leg_couplings_.reserve(static_cast<std::size_t>((8 + 8 * models::LipmWalking::max_com_faces) * N_));
  }
  u_lower_.setZero(nu);
  u_upper_.setZero(nu);
  h_lower_.setZero(nh);
  h_upper_.setZero(nh);
}

WalkingMpc::SizedSolver& WalkingMpc::solver_for(int layout, int n, int m) {
  for (SizedSolver& s : solvers_)
    if (s.layout == layout && s.n == n && s.m == m) return s;
  solvers::qp::QpSettings settings;
  settings.max_iterations = scenario_.controller.max_qp_iterations;
  solvers_.push_back({layout, n, m, std::make_unique<solvers::qp::DenseQpSolver>(n, m, settings), nullptr});
  return solvers_.back();
}

solvers::qp::SoftConstraintQpSolver* WalkingMpc::soft_solver(SizedSolver& s) {
  if (!s.soft && scenario_.controller.soft_constraint_penalty > 0) {
    solvers::qp::SoftConstraintSettings soft;
    soft.penalty = scenario_.controller.soft_constraint_penalty;
    soft.qp.max_iterations = scenario_.controller.max_qp_iterations;
    s.soft = std::make_unique<solvers::qp::SoftConstraintQpSolver>(s.n, s.m, soft);
  }
  return s.soft.get();
}

void WalkingMpc::set_stage_data(const GaitSchedule& gait, const MpcMeasurement& in) {
  const Robot& robot = scenario_.robot;
  const bool reference_is_zero =
      in.velocity_reference.squaredNorm() == 0.0 && in.yaw_rate_reference == 0.0;
  gait.preview(reference_is_zero, preview_);
  const bool height_given = in.com_height.size() == N_ && in.com_height_acceleration.size() == N_;
  if (!height_given && scenario_.vertical.enabled)  // the scenario's predefined height (§3.1)
    preview_com_height(gait, reference_is_zero, scenario_.vertical, robot.com_height, scenario_.horizon.sample_time,
                       height_, height_acceleration_);

  const FootPose middle{0.5 * (in.left.position + in.right.position),
                        0.5 * (in.left.yaw + in.right.yaw)};
  const auto pose = [&](Support s) -> const FootPose& {
    return s == Support::Left ? in.left : s == Support::Right ? in.right : middle;
  };
  const Support current = gait.current_support();
  const Eigen::Vector2d f0 = pose(current).position;
  x0_ << in.com, f0;

  // CoP rectangles (2.57): one sole shrunk by the margin; standing, both aligned soles.
  const double half_x = 0.5 * robot.sole_length - robot.cop_margin;
  const double half_y = 0.5 * robot.sole_width - robot.cop_margin;
  const double half_y_double = 0.5 * (robot.feet_distance + robot.sole_width) - robot.cop_margin;
  const double T = scenario_.horizon.sample_time;
  constexpr int nh = models::LipmWalking::nh, capture_row = models::LipmWalking::capture_row;

  // c^z, c̈^z at sample k (k = 0: now), for the toe rows' CoP z_k and the touchdown rows' band.
  HeightState now{robot.com_height, 0.0, 0.0};
  if (height_given && !std::isnan(in.com_height_now))
    now = {in.com_height_now, 0.0, in.com_height_acceleration_now};
  else if (scenario_.vertical.enabled)
    now = com_height_at(gait, scenario_.vertical, robot.com_height, T);
  sample_height_(0) = now.position;
  sample_acceleration_(0) = now.acceleration;
  sample_height_.segment(1, N_) = height_given ? in.com_height : height_;
  sample_acceleration_.segment(1, N_) = height_given ? in.com_height_acceleration : height_acceleration_;
  sample_height_(N_ + 1) = sample_height_(N_);
  // The polygons hold for the heights they were computed for: a predefined height beyond them
  // (over a single support, where no row constrains the CoM) is one no scheme can make realisable.
  if (reachable_)
    for (int k = 0; k <= N_; ++k)
      if (sample_height_(k) < reachable_->lowest() || sample_height_(k) > reachable_->highest()) {
        char text[320];
        std::snprintf(text, sizeof text,
                      "the CoM height is %.4f m %d samples ahead, outside the heights the biped's legs reach, %.3f to "
                      "%.3f m (reachability.reachable_set): lower robot.com_height or vertical.redirection_speed",
                      sample_height_(k), k, reachable_->lowest(), reachable_->highest());
        throw std::runtime_error(text);
      }

  Support support = current;  // the support of sample k
  for (int k = 0; k < N_; ++k) {
    const PreviewStage& s = preview_[static_cast<std::size_t>(k)];
    // Yaws of the supports of samples k and k + 1, and the reference in the world frame (2.26).
    const bool planned = in.support_yaw.size() == N_;
    const double yaw = planned && k > 0 ? in.support_yaw(k - 1) : pose(support).yaw;
    const double next_yaw = planned ? in.support_yaw(k) : pose(s.next_support).yaw;
    stage_reference_.col(k) = in.trunk_yaw.size() == N_
                                  ? rotate(in.trunk_yaw(k), in.velocity_reference)
                                  : in.velocity_reference;
    parameters_.head<10>() << stage_reference_.col(k), std::cos(next_yaw), std::sin(next_yaw), std::cos(yaw),
        std::sin(yaw), sample_height_(k + 1), sample_acceleration_(k + 1), sample_height_(k), sample_acceleration_(k);
    parameters_.tail<models::LipmWalking::np - 10>().setZero();

    u_lower_.head<2>().setConstant(-kInf);  // jerks
    u_upper_.head<2>().setConstant(kInf);
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    bool free_step = false;
    switch (s.transition) {
      case Transition::None:
        break;
      case Transition::StartWalking:
        shift = pose(s.next_support).position - middle.position;
        break;
      case Transition::Landed:
        shift = pose(s.next_support).position - f0;
        break;
      case Transition::StopWalking:  // the other foot lands aligned, the CoP may use both soles
        shift = rotate(yaw,
                       {0.0, 0.5 * (support == Support::Right ? 1.0 : -1.0) * robot.feet_distance});
        break;
      case Transition::Landing:
        free_step = true;
        break;
    }
    if (free_step) {
      u_lower_.tail<2>().setConstant(-kInf);
      u_upper_.tail<2>().setConstant(kInf);
      if (s.foot_in_air) {  // (2.25) as a box: the foot in the air flies at most v_max
        const Eigen::Vector2d centre = in.foot_in_air - f0;
        const double radius = k * T * robot.max_foot_speed;
        u_lower_.tail<2>() = centre.array() - radius;
        u_upper_.tail<2>() = centre.array() + radius;
      }
    } else {
      u_lower_.tail<2>() = shift;
      u_upper_.tail<2>() = shift;
    }
    transcription_->set_control_bounds(k, u_lower_, u_upper_);

    const double hy = s.next_support == Support::Double ? half_y_double : half_y;
    h_lower_.head<2>() << -half_x, -hy;
    h_upper_.head<2>() << half_x, hy;
    h_lower_.tail(nh - 2).setConstant(-kInf);
    h_upper_.tail(nh - 2).setConstant(kInf);
    if (k == N_ - 1 && s.next_support == Support::Double) {
      // The preview ends standing: its last capture point inside the CoP region shrunk by
      // capture_margin, where the CoP can hold the CoM at rest and still has room to correct.
      // Without it the velocity cost (2.26) brings the CoM to rest wherever it is, also on
      // the edge of the region or just behind it, from where it slowly falls.
      const double margin = scenario_.controller.capture_margin;
      h_lower_.segment<2>(capture_row) << -half_x + margin, -half_y_double + margin;
      h_upper_.segment<2>(capture_row) << half_x - margin, half_y_double - margin;
    }
    if (free_step) {  // the foot-placement polygon of the landing foot (2.62)
      const int first = models::LipmWalking::placement_row(s.next_support == Support::Right);
      for (int j = 0; j < model_.polygon_edges; ++j)
        if (!reachable_ || inner_edge_[static_cast<std::size_t>(j)])
          h_upper_(first + j) = model_.polygon_offsets[static_cast<std::size_t>(j)];
    }
    // The CoM within reach of both feet at the double support's ends (3.8)–(3.9), (3.17); at a
    // touchdown happening now the CoM and the landed foot are measured: (3.9) is not a constraint.
    if (reachable_ && support != Support::Double &&
        (s.transition == Transition::Landing || s.transition == Transition::Landed))
      set_com_rows(k, support, s.next_support, s.transition == Transition::Landing);
    stage_parameters_.col(k) = parameters_;
    transcription_->set_constraint_bounds(k, h_lower_, h_upper_);
    if (!steps_.empty()) {
      steps_[static_cast<std::size_t>(k)] = shift;
      step_free_[static_cast<std::size_t>(k)] = free_step;
    }
    support = s.next_support;
  }
  if (scenario_.three_mass.enabled) set_leg_terms(gait, in, f0);
  for (int k = 0; k < N_; ++k) transcription_->set_parameters(k, stage_parameters_.col(k));
  transcription_->set_parameters(N_, stage_parameters_.col(N_ - 1));
  transcription_->set_initial_state(x0_);
}

void WalkingMpc::set_leg_terms(const GaitSchedule& gait, const MpcMeasurement& in, const Eigen::Vector2d& f0) {
  using M = models::LipmWalking;
  LegPreviewInput legs;
  legs.preview = preview_;
  legs.steps = steps_;
  legs.step_free = step_free_;
  legs.current = gait.current_support();
  legs.sample_in_support = gait.standing() ? 0 : gait.sample_in_support();
  legs.samples_per_support = gait.samples_per_support();
  legs.sample_time = scenario_.horizon.sample_time;
  legs.gravity = scenario_.robot.gravity;
  if (!gait.standing()) {
    legs.swing_position = in.foot_in_air - f0;
    legs.swing_velocity = in.foot_in_air_velocity;
    legs.swing_acceleration = in.foot_in_air_acceleration;
    legs.lift_off = (gait.current_support() == Support::Left ? in.right : in.left).position - f0;
  }
  legs.waist_height_acceleration = std::span<const double>(sample_acceleration_.data() + 1, static_cast<std::size_t>(N_));
  legs.waist_height_acceleration_now = sample_acceleration_(0);
  for (int k = 0; k < N_; ++k)
    support_yaw_[static_cast<std::size_t>(k)] = std::atan2(stage_parameters_(3, k), stage_parameters_(2, k));
  legs.support_yaw = support_yaw_;
  preview_leg_cop_terms(scenario_.three_mass, legs, leg_terms_, leg_terms_now_);
  // λ, σ into the stages' parameters: of sample k + 1 for the CoP rows (2.57), of sample k for
  // the toe rows (3.17). The couplings κ Δf_j into the CoP rows of stage k, turned into its
  // support's frame (h0 = c dx + s dy, h1 = c dy − s dx), and into its toe rows along the rear
  // foot (−(Δb_j / z⁺_max) (c' dx + s' dy), c', s' of the yaw at k).
  leg_couplings_.clear();
  for (int k = 0; k < N_; ++k) {
    const LegCopTerms& t = leg_terms_[static_cast<std::size_t>(k)];
    const LegCopTerms& before = k > 0 ? leg_terms_[static_cast<std::size_t>(k - 1)] : leg_terms_now_;
    auto p = stage_parameters_.col(k);
    p(M::leg_parameter) = t.leg_share;
    p.segment<2>(M::leg_parameter + 1) = t.constant;
    p(M::leg_now_parameter) = before.leg_share;
    p.segment<2>(M::leg_now_parameter + 1) = before.constant;
    Eigen::Matrix2d to_support;  // Rᵀ of the support at k + 1
    to_support << p(2), p(3), -p(3), p(2);
    for (const StepCoupling& step : t.steps) {
      if (step.stage < 0) continue;
      const Eigen::Matrix2d K = to_support * step.coefficient;
      for (int row = 0; row < 2; ++row)
        for (int axis = 0; axis < 2; ++axis) leg_couplings_.push_back({k, row, step.stage, 2 + axis, K(row, axis)});
    }
    const Eigen::RowVector2d along(p(4), p(5));  // the rear foot's axis at k
    for (int j = 0; j < M::max_com_faces; ++j) {
      const double toe = p(M::toe_parameter + j);
      if (toe == 0.0) continue;
      for (const StepCoupling& step : before.steps) {
        if (step.stage < 0) continue;
        const Eigen::RowVector2d K = -toe * along * step.coefficient;
        for (int instant = 0; instant < 2; ++instant)
          for (int axis = 0; axis < 2; ++axis)
            leg_couplings_.push_back({k, M::liftoff_row(instant) + j, step.stage, 2 + axis, K(axis)});
      }
    }
  }
}

void WalkingMpc::tightest_offsets(Support side, bool on_toe, double low, double high) {
  const robot::ReachableSet& set = *reachable_;
  if (low < set.lowest() || high > set.highest()) {
    char text[240];
    std::snprintf(text, sizeof text,
                  "the CoM height %.4f m is outside the heights the biped's legs reach, %.3f to %.3f m "
                  "(reachability.reachable_set, robot/reachable_set.hpp)",
                  low < set.lowest() ? low : high, set.lowest(), set.highest());
    throw std::runtime_error(text);
  }
  com_offsets_.fill(kInf);
  const robot::Side leg = side == Support::Left ? robot::Side::Left : robot::Side::Right;
  for (const robot::ReachableBand& band : set.bands) {
    if (band.high < low || band.low > high) continue;
    const robot::ReachablePolygon& polygon = band.polygon(leg, on_toe);
    for (std::size_t j = 0; j < polygon.offsets.size(); ++j) com_offsets_[j] = std::min(com_offsets_[j], polygon.offsets[j]);
  }
}

void WalkingMpc::set_com_rows(int k, Support rear, Support landing, bool touchdown_rows) {
  using M = models::LipmWalking;
  const int faces = reachable_->options.faces;
  const auto h = [&](int sample) { return sample_height_(std::clamp(sample, 0, N_ + 1)); };
  // (3.9): against the landing foot, flat, at samples k and k − 1 (if it is not past)
  for (int instant = 0; touchdown_rows && instant < (k > 0 ? 2 : 1); ++instant) {
    tightest_offsets(landing, false, std::min(h(k), h(k - instant)), std::max(h(k), h(k - instant)));
    for (int j = 0; j < faces; ++j) h_upper_(M::touchdown_row(instant) + j) = com_offsets_[static_cast<std::size_t>(j)];
  }
  // Against the foot lifting off at samples k + 1 and k + 2, flat (3.8) or on its toe (3.17):
  // bⱼ + s Δbⱼ, s = (z⁺ − toe joint) / z⁺_max the CoP's share of the way from the toe joint to the
  // sole's shrunk front edge, Δbⱼ the on-toe polygon's offset minus the flat one's (the secant of
  // figure 3.3 between the flat foot and the toe angle of the on-toe polygons). Behind the toe
  // joint (s < 0) the secant extrapolates: faces it widens shrink, which is conservative; a face
  // it narrows would widen, so such a face keeps the on-toe bound whatever the CoP (conservative:
  // these face backwards, where the CoM never is at lift-off). The bands of both instants' heights.
  const double low = std::min(h(k + 1), h(k + 2)), high = std::max(h(k + 1), h(k + 2));
  tightest_offsets(rear, false, low, high);
  flat_offsets_ = com_offsets_;
  const bool toes = scenario_.reachability.uses_toes();
  if (toes) tightest_offsets(rear, true, low, high);
  for (int j = 0; j < faces; ++j) {
    const double b = flat_offsets_[static_cast<std::size_t>(j)];
    const double widening = toes ? com_offsets_[static_cast<std::size_t>(j)] - b : 0.0;
    const double bound = widening > 0.0 ? b - widening * toe_joint_ / max_cop_beyond_toe_ : b + widening;
    for (int instant = 0; instant < 2; ++instant) h_upper_(M::liftoff_row(instant) + j) = bound;
    parameters_(M::toe_parameter + j) = widening > 0.0 ? widening / max_cop_beyond_toe_ : 0.0;
  }
}

WalkingMpc::SizedSolver& WalkingMpc::build_qp(const GaitSchedule& gait, const MpcMeasurement& measurement) {
  set_stage_data(gait, measurement);
  // The model is linear: its QP at w = 0 is the OCP itself, and one solve is exact.
  transcription_->linearize(w_, ocp::HessianKind::GaussNewton, nullptr, qp_);
  condenser_.condense(qp_);
  if (scenario_.three_mass.enabled) condenser_.add_path_control_terms(leg_couplings_);
  if (!mean_velocity_terms_.empty()) {
    for (int r = 0; r < mean_velocity_target_.size(); r += 2) {  // window ending at r / 2 + 1
      const int stage = r / 2, end = stage + 1;
      mean_velocity_target_.segment<2>(r) = stage_reference_.col(stage);
      const int start = end - mean_velocity_lag_;  // < 0: a measured past position
      if (start < 0 && measurement.com_history.cols() == mean_velocity_lag_)
        mean_velocity_target_.segment<2>(r) +=
            measurement.com_history.col(start + mean_velocity_lag_) / two_steps_;
    }
    condenser_.add_state_least_squares(mean_velocity_terms_, mean_velocity_target_,
                                       scenario_.weights.mean_velocity);
  }
  condenser_.embed(x0_);
  return solver_for(condenser_.layout_id(), condenser_.qp().n(), condenser_.qp().m());
}

int WalkingMpc::prepare(GaitSchedule gait, MpcMeasurement measurement, std::span<const SampleAhead> samples) {
  have_working_set_ = false;  // the condenser's last layout is no longer the last step's
  const std::size_t before = solvers_.size();
  for (const SampleAhead& sample : samples) {
    measurement.velocity_reference = sample.reference.head<2>();
    measurement.yaw_rate_reference = sample.reference(2);
    const std::size_t known = solvers_.size();
    try {
      SizedSolver& solver = build_qp(gait, measurement);
      if (solvers_.size() != known) {  // a phase met first: H factorised, the workspace's pages mapped
        solver.hard->prepare(condenser_.qp());
        solver.hard->touch_workspace();
      }
    } catch (const std::exception&) {
      break;  // the same sample throws again in the walk, with the walk's context
    }
    gait.advance(sample.next_reference_is_zero);
  }
  return static_cast<int>(solvers_.size() - before);
}

const MpcSolution& WalkingMpc::step(const GaitSchedule& gait, const MpcMeasurement& measurement) {
  namespace qp = solvers::qp;
  const double start = platform::thread_cpu_us();  // thread CPU time: the sample's own cost
  MpcSolution& out = solution_;
  out.infeasible = out.used_previous_plan = out.inaccurate = false;

  const std::size_t known = solvers_.size();
  SizedSolver& solver = build_qp(gait, measurement);
  solvers_built_in_steps_ += static_cast<int>(solvers_.size() - known);
  const qp::QpProblem& problem = condenser_.qp();
  const int n = problem.n(), m = problem.m();
  out.qp_variables = n;
  out.qp_constraints = m;
  const double built = platform::thread_cpu_us();

  const qp::WorkingSet* warm = nullptr;
  if (have_working_set_ && scenario_.controller.warm_start) {
    condenser_.shift_working_set(working_set_, shifted_set_);
    warm = &shifted_set_;
  }
  const qp::QpResult* result = &solver.hard->solve(problem, warm);
  out.status = result->status;
  out.qp_iterations = result->iterations;
  // An inaccurate solution is the best plan there is: used, and counted (summary.json).
  const auto usable = [](qp::QpStatus s) { return s == qp::QpStatus::Solved || s == qp::QpStatus::Inaccurate; };
  if (!usable(result->status)) {
    out.infeasible = true;
    result = nullptr;
    if (qp::SoftConstraintQpSolver* softened = soft_solver(solver)) {
      const qp::SoftQpResult& soft =
          softened->solve(problem, static_cast<const qp::WorkingSet*>(nullptr));
      out.qp_iterations += soft.iterations;
      out.status = soft.status;
      if (usable(soft.status)) {
        soft_view_.x = soft.x;
        soft_view_.working_set = soft.working_set.active;
        result = &soft_view_;
      }
    }
  }
  out.inaccurate = result && out.status == qp::QpStatus::Inaccurate;
  out.solve_us = platform::thread_cpu_us() - built;
  out.build_us = built - start;

  constexpr int nx = models::LipmWalking::nx;
  if (result) {
    working_set_ = result->working_set;
    have_working_set_ = true;
    condenser_.expand_primal(*result, plan_);
    previous_plan_ = plan_;
    previous_plan_age_ = 0;
  } else {  // keep walking on the previous plan, shifted (issue 5: survive, count, report)
    have_working_set_ = false;
    out.used_previous_plan = true;
    ++previous_plan_age_;
    plan_ = previous_plan_;
  }
  const int age = result ? 0 : std::min(previous_plan_age_, N_ - 1);
  out.jerk = plan_.segment(transcription_->u_offset(age), 2);
  out.has_landing = false;
  for (int k = 0; k < N_; ++k) {
    const Transition t = preview_[static_cast<std::size_t>(k)].transition;
    if (t == Transition::Landing || t == Transition::Landed) {
      out.has_landing = true;
      out.landing_foot = preview_[static_cast<std::size_t>(k)].next_support;
      const int stage = std::min(k + 1 + age, N_);
      out.landing = plan_.segment(transcription_->x_offset(stage) + nx - 2, 2);
      break;
    }
  }
  return out;
}

}  // namespace stride::walking
