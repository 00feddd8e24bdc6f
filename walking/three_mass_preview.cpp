#include <stride/walking/three_mass_preview.hpp>

#include <cmath>
#include <stdexcept>

#include <stride/walking/swing_foot.hpp>

namespace stride::walking {

namespace {

// A horizontal quintic from `now` to rest at `landing` over `duration`, and the swing's height
// profile, both from SwingFootTrajectory (so that the MPC previews what the closed loop flies).
SwingFootTrajectory quintic(const Eigen::Vector2d& position, const Eigen::Vector2d& velocity,
                            const Eigen::Vector2d& acceleration, const Eigen::Vector2d& landing, double duration,
                            double step_height) {
  FootState now;
  now.position.head<2>() = position;
  now.velocity.head<2>() = velocity;
  now.acceleration.head<2>() = acceleration;
  SwingFootTrajectory t;
  t.start(now, 0.0, landing, 0.0, duration, step_height);
  return t;
}

}  // namespace

void preview_leg_cop_terms(const ThreeMassSection& m, const LegPreviewInput& in, std::span<LegCopTerms> out,
                           LegCopTerms& now) {
  const int N = static_cast<int>(in.preview.size());
  if (static_cast<int>(out.size()) != N || static_cast<int>(in.steps.size()) != N ||
      static_cast<int>(in.step_free.size()) != N || static_cast<int>(in.waist_height_acceleration.size()) != N ||
      static_cast<int>(in.support_yaw.size()) != N)
    throw std::invalid_argument(
        "preview_leg_cop_terms: the preview, steps, step_free, support_yaw, waist heights and out need " +
        std::to_string(N) + " entries each");
  const double T = in.sample_time, g = in.gravity;
  const int P = in.samples_per_support;
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero(), unit_x(1.0, 0.0);
  // A swing from lift-off to touchdown, (P − 1) T: x is S, z the height profile.
  const SwingFootTrajectory swing =
      quintic(zero, zero, zero, unit_x, (P - 1) * T, SwingFootTrajectory::kDefaultStepHeight);
  // The swing in the air now: the replanned quintic to a landing at f_0 (its part in the
  // measured state) and S of the time left.
  const double time_left = (P - 1 - in.sample_in_support) * T;
  const bool in_air_now = in.current != Support::Double && time_left > 0.0;
  const SwingFootTrajectory from_now =
      in_air_now ? quintic(in.swing_position, in.swing_velocity, in.swing_acceleration, zero, time_left, 0.0)
                 : SwingFootTrajectory();
  const SwingFootTrajectory to_landing =
      in_air_now ? quintic(zero, zero, zero, unit_x, time_left, 0.0) : SwingFootTrajectory();

  // A step Δf_k, times the matrix K, into σ (fixed) or as a coupling (free).
  const auto add_step = [&](LegCopTerms& terms, int stage, const Eigen::Matrix2d& K) {
    if (in.step_free[static_cast<std::size_t>(stage)]) {
      for (StepCoupling& c : terms.steps)
        if (c.stage == stage || c.stage < 0) {
          c.stage = stage;
          c.coefficient += K;
          return;
        }
      throw std::logic_error("preview_leg_cop_terms: a sample reads more than two steps");
    }
    terms.constant += K * in.steps[static_cast<std::size_t>(stage)];
  };
  // The reflection about the support foot's axis: the step after, beyond the horizon.
  const auto mirror = [](double yaw) {
    const double c = std::cos(2.0 * yaw), s = std::sin(2.0 * yaw);
    return (Eigen::Matrix2d() << c, s, s, -c).finished();
  };
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  // Twice the shift for the steps that move the support from or to the feet's midpoint.
  const auto factor_of = [&](int stage) {
    const Transition t = in.preview[static_cast<std::size_t>(stage)].transition;
    return t == Transition::StartWalking || t == Transition::StopWalking ? 2.0 : 1.0;
  };

  // Sample 0: the swing foot as measured.
  now = LegCopTerms{};
  const double waist_now = m.waist_mass * (g + in.waist_height_acceleration_now);
  if (in.current == Support::Double) {
    now.leg_share = 1.0 - waist_now / (waist_now + 2.0 * m.leg_mass * g);
  } else {
    const FootState lifted = swing.at(in.sample_in_support * T);
    const double height = lifted.position.z() + m.leg_height, vertical = lifted.acceleration.z() + g;
    const double total = waist_now + m.leg_mass * g + m.leg_mass * vertical;
    now.leg_share = 1.0 - waist_now / total;
    now.constant = m.leg_mass / total * (vertical * in.swing_position - height * in.swing_acceleration);
  }

  Support support = in.current;
  int j = in.sample_in_support, start = -1;  // sample i's index in its support, the stage that began it (−1: now)
  int end = -2;                              // the stage that ends it (−1: beyond the horizon; −2: to find)
  for (int k = 0; k < N; ++k) {
    const PreviewStage& stage = in.preview[static_cast<std::size_t>(k)];
    if (stage.transition != Transition::None) {
      support = stage.next_support;
      j = 0;
      start = k;
      end = -2;
    } else {
      ++j;
    }
    const int i = k + 1;
    if (end == -2) {
      end = -1;
      for (int e = i; e < N && end < 0; ++e)
        if (in.preview[static_cast<std::size_t>(e)].transition != Transition::None) end = e;
    }
    LegCopTerms& terms = out[static_cast<std::size_t>(k)];
    terms = LegCopTerms{};
    const double waist = m.waist_mass * (g + in.waist_height_acceleration[static_cast<std::size_t>(k)]);
    if (support == Support::Double) {
      terms.leg_share = 1.0 - waist / (waist + 2.0 * m.leg_mass * g);
      continue;
    }
    const FootState lifted = swing.at(j * T);  // since lift-off: x is S, z the height
    const double height = lifted.position.z() + m.leg_height, vertical = lifted.acceleration.z() + g;
    const double total = waist + m.leg_mass * g + m.leg_mass * vertical;
    terms.leg_share = 1.0 - waist / total;
    const double mu = m.leg_mass / total;
    // γ relative to f: (c̈^z + g)(c − f) − c^z c̈ with c − f = α_n Δf_n + α_p Δf_p + q.
    double alpha_n, alpha_p, beta_n, beta_p;
    if (start >= 0 || !in_air_now) {
      alpha_n = lifted.position.x(), alpha_p = lifted.position.x() - 1.0;  // S, S − 1
      beta_n = beta_p = lifted.acceleration.x();                              // S̈
    } else {
      const FootState s = to_landing.at(i * T), q = from_now.at(i * T);
      alpha_n = s.position.x(), alpha_p = 0.0;
      beta_n = s.acceleration.x(), beta_p = 0.0;
      terms.constant = mu * (vertical * q.position.head<2>() - height * q.acceleration.head<2>());
    }
    const double kappa_n = mu * (vertical * alpha_n - height * beta_n);
    const double kappa_p = mu * (vertical * alpha_p - height * beta_p);
    const double yaw = in.support_yaw[static_cast<std::size_t>(k)];
    if (start >= 0) {
      add_step(terms, start, kappa_p * factor_of(start) * I);
      if (end >= 0)
        add_step(terms, end, kappa_n * factor_of(end) * I);
      else  // lands beyond the horizon: the step before, mirrored
        add_step(terms, start, kappa_n * factor_of(start) * mirror(yaw));
    } else if (end >= 0) {
      add_step(terms, end, kappa_n * factor_of(end) * I);
    } else {  // beyond the horizon: the step it lifted off from (f − lift-off), mirrored
      terms.constant -= kappa_n * (mirror(yaw) * in.lift_off);
    }
  }
}

}  // namespace stride::walking
