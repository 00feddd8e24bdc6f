#include <stride/walking/orientation.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

// How this follows the ten points of §2.8.5, and where it simplifies them:
//  1.   ω_ref is constant over the horizon; the trunk reaches the target rate ω_t after an
//       acceleration phase and keeps it. The phase is a quartic in yaw (cubic in rate) from
//       (ω_c, α_c) to (ω_t, 0). From α_c = 0 it lasts `acceleration_duration`; mid-phase
//       (α_c ≠ 0 towards ω_t) it lasts the remainder of the phase from rest that passes
//       through (ω_c, α_c), so a plan re-planned one sample later continues the same phase.
//  2.   |ω_t| ≤ Δθ̇_max (the support foot is at rest, so (2.32) bounds the trunk rate).
//  4–5. The peak acceleration of a phase from rest, 1.5 |ω_t − ω_c| / duration in its middle,
//       bounds |ω_t − ω_c|; the exact peak (any α_c) is verified with the rest.
//  6.   Each previewed support foot is aligned with the trunk at the middle of its phase.
//  7.   Its yaw moves over the swing (from the lift-off, or from now for the foot in the air, to
//       the touchdown) along a cubic at rest at both ends, whose rate peaks at 1.5 Δψ / T_s
//       mid-swing; the hip's rate there, that minus the trunk's, is kept within Δθ̇_max by
//       clamping the landing yaw (a foot landing now keeps its yaw).
//  8.   It is then clamped to within max_feet_yaw of the latest yaw of the other foot,
//  9.   and to within what one swing at the maximal hip rate turns over its own support
//       (1.5⁻¹ T_support Δθ̇_max), so that the next step can always align the feet for a
//       rectangular double support.
//  3,10. (2.31)–(2.33) are verified in continuous time against every foot while it is on the
//       ground, i.e. over its support samples widened by the adjacent double supports; on a
//       violation the whole plan restarts with a reduced ω_t. The reduction is a bisection on
//       the segment from the bounded ω_ref to the most conservative target (0, or as close to
//       it as the acceleration limit allows), so the result is feasible whenever that
//       conservative target is and turns as much as the bisection resolution allows.

#include <stride/ocp/format_number.hpp>

namespace stride::walking {

namespace {

constexpr double kTolerance = 1e-9;  // slack of the limit checks [rad, rad/s, rad/s²]

using ocp::format_number;

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("plan_orientations: " + message);
}

void require_finite(double value, const char* what) {
  if (!std::isfinite(value)) fail(std::string(what) + " is " + format_number(value));
}

void require_positive(double value, const char* what) {
  if (!(std::isfinite(value) && value > 0.0))
    fail(std::string(what) + " is " + format_number(value) + ", needs a finite value > 0");
}

void validate(const OrientationInput& in) {
  require_positive(in.sample_time, "sample time T");
  if (in.samples < 1) fail("N = " + std::to_string(in.samples) + " samples, needs N >= 1");
  require_finite(in.trunk_yaw, "trunk yaw");
  require_finite(in.trunk_yaw_rate, "trunk yaw rate");
  require_finite(in.trunk_yaw_acceleration, "trunk yaw acceleration");
  require_finite(in.reference_yaw_rate, "reference yaw rate");
  require_finite(in.support_foot_yaw, "support foot yaw");
  require_positive(in.limits.trunk_foot_yaw, "limit trunk_foot_yaw");
  require_positive(in.limits.trunk_foot_yaw_rate, "limit trunk_foot_yaw_rate");
  require_positive(in.limits.trunk_foot_yaw_accel, "limit trunk_foot_yaw_accel");
  require_positive(in.limits.feet_yaw, "limit feet_yaw");
  require_positive(in.acceleration_duration, "acceleration duration");
  int previous_last = 0;
  for (std::size_t k = 0; k < in.steps.size(); ++k) {
    const SupportPhase& p = in.steps[k];
    const std::string name = "steps[" + std::to_string(k) + "] (samples " +
                             std::to_string(p.first_sample) + ".." + std::to_string(p.last_sample) +
                             ")";
    if (p.first_sample < 1 || p.first_sample > in.samples)
      fail(name + " starts outside the samples 1.." + std::to_string(in.samples));
    if (p.first_sample > p.last_sample) fail(name + " ends before it starts");
    if (p.first_sample <= previous_last)
      fail(name + " starts before the previous step ends (sample " + std::to_string(previous_last) +
           ")");
    previous_last = p.last_sample;
  }
}

// The roots of c0 + c1 τ + c2 τ² in (a, b), ascending (none for an identically zero one).
std::array<double, 2> quadratic_roots(double c0, double c1, double c2, double a, double b,
                                      int& count) {
  std::array<double, 2> roots{};
  count = 0;
  auto keep = [&](double r) {
    if (r > a && r < b) roots[count++] = r;
  };
  if (std::abs(c2) < 1e-300) {
    if (std::abs(c1) > 1e-300) keep(-c0 / c1);
  } else {
    const double discriminant = c1 * c1 - 4.0 * c2 * c0;
    if (discriminant >= 0.0) {
      const double q = -0.5 * (c1 + std::copysign(std::sqrt(discriminant), c1));
      const double r1 = q / c2;
      const double r2 = q != 0.0 ? c0 / q : r1;
      keep(std::min(r1, r2));
      if (r2 != r1) keep(std::max(r1, r2));
    }
  }
  return roots;
}

// c^θ(t) of the file comment: on [0, D] the rate is ω(τ) = ω_c + α_c τ + k2 τ² + k3 τ³ with
// ω(D) = ω_t and ω̇(D) = 0, the yaw its integral (a quartic); from D on the rate is ω_t.
class TrunkYaw {
 public:
  TrunkYaw(double yaw, double rate, double acceleration, double target_rate, double phase_duration)
      : yaw0_(yaw),
        rate0_(rate),
        accel0_(acceleration),
        target_(target_rate),
        duration_(phase_duration) {
    if (duration_ > 0.0) {
      // [1 1; 2 3] (k2 D², k3 D³) = (r0, r1 D), r0 = ω_t − ω_c − α_c D, r1 = −α_c.
      const double D = duration_;
      const double r0 = target_ - rate0_ - accel0_ * D, r1D = -accel0_ * D;
      k2_ = (3.0 * r0 - r1D) / (D * D);
      k3_ = (-2.0 * r0 + r1D) / (D * D * D);
    }
    yaw_at_end_ = yaw_in_phase(duration_);
  }

  double target_rate() const { return target_; }
  double phase_duration() const { return duration_; }

  double yaw(double t) const {
    return t < duration_ ? yaw_in_phase(t) : yaw_at_end_ + target_ * (t - duration_);
  }
  double rate(double t) const {
    return t < duration_ ? rate0_ + t * (accel0_ + t * (k2_ + t * k3_)) : target_;
  }
  double acceleration(double t) const {
    return t < duration_ ? accel0_ + t * (2.0 * k2_ + 3.0 * k3_ * t) : 0.0;
  }

  /// max |ω| over [0, end].
  double max_abs_rate(double end) const {
    double m = std::abs(rate(0.0));
    const double phase_end = std::min(duration_, end);
    if (phase_end > 0.0) {
      int n = 0;
      const auto roots = quadratic_roots(accel0_, 2.0 * k2_, 3.0 * k3_, 0.0, phase_end, n);
      for (int i = 0; i < n; ++i) m = std::max(m, std::abs(rate(roots[i])));
      m = std::max(m, std::abs(rate_in_phase(phase_end)));
    }
    if (end > duration_) m = std::max(m, std::abs(target_));
    return m;
  }

  /// max |ω̇| over [0, end]: the acceleration is quadratic on the phase, zero after it.
  double max_abs_acceleration(double end) const {
    const double phase_end = std::min(duration_, end);
    if (!(phase_end > 0.0)) return 0.0;
    double m = std::max(std::abs(accel0_), std::abs(acceleration(phase_end)));
    if (std::abs(k3_) > 1e-300) {
      const double vertex = -k2_ / (3.0 * k3_);
      if (vertex > 0.0 && vertex < phase_end) m = std::max(m, std::abs(acceleration(vertex)));
    }
    return m;
  }

  /// min and max of c^θ over [a, b]: at the ends or where ω = 0 inside the phase, found on
  /// the pieces between the roots of ω̇ where ω is monotonic.
  std::array<double, 2> yaw_range(double a, double b) const {
    std::array<double, 2> range = {std::min(yaw(a), yaw(b)), std::max(yaw(a), yaw(b))};
    const double phase_end = std::min(duration_, b);
    if (!(phase_end > a)) return range;
    int n = 0;
    const auto turns = quadratic_roots(accel0_, 2.0 * k2_, 3.0 * k3_, a, phase_end, n);
    std::array<double, 4> knots{};
    int count = 0;
    knots[count++] = a;
    for (int i = 0; i < n; ++i) knots[count++] = turns[i];
    knots[count++] = phase_end;
    for (int i = 0; i + 1 < count; ++i) {
      double lo = knots[i], hi = knots[i + 1];
      const double rate_lo = rate_in_phase(lo), rate_hi = rate_in_phase(hi);
      if (rate_lo * rate_hi > 0.0) continue;  // no zero of the monotonic ω in between
      for (int iteration = 0; iteration < 100 && hi - lo > 1e-15; ++iteration) {
        const double mid = 0.5 * (lo + hi);
        if ((rate_in_phase(mid) > 0.0) == (rate_lo > 0.0))
          lo = mid;
        else
          hi = mid;
      }
      const double extremum = yaw(0.5 * (lo + hi));
      range[0] = std::min(range[0], extremum);
      range[1] = std::max(range[1], extremum);
    }
    return range;
  }

 private:
  double yaw_in_phase(double t) const {
    return yaw0_ + t * (rate0_ + t * (0.5 * accel0_ + t * (k2_ / 3.0 + t * k3_ / 4.0)));
  }
  double rate_in_phase(double t) const { return rate0_ + t * (accel0_ + t * (k2_ + t * k3_)); }

  double yaw0_, rate0_, accel0_, target_, duration_;
  double k2_ = 0.0, k3_ = 0.0, yaw_at_end_ = 0.0;
};

// Duration of the acceleration phase from (ω_c, α_c) to ω_t (point 1). A phase from rest of
// duration D_0 and rate change Δ has, at its phase s ∈ [0, 1), the remaining change
// Δ (1 − s)² (1 + 2s) and the acceleration 6 Δ s (1 − s) / D_0; their ratio fixes s through
// ρ = α_c D_0 / (ω_t − ω_c) = 6 s / ((1 − s)(1 + 2s)), i.e. 2ρ s² + (6 − ρ) s − ρ = 0, and the
// phase lasts the remaining (1 − s) D_0. An acceleration of zero or against the change starts
// a new phase of D_0.
double acceleration_phase_duration(double rate, double acceleration, double target,
                                   double nominal_duration) {
  const double change = target - rate;
  if (std::abs(change) <= 1e-12 && std::abs(acceleration) <= 1e-12) return 0.0;
  if (!(change * acceleration > 0.0)) return nominal_duration;
  const double rho = acceleration * nominal_duration / change;
  // The positive root, in the form without cancellation.
  const double s =
      2.0 * rho / ((6.0 - rho) + std::sqrt((6.0 - rho) * (6.0 - rho) + 8.0 * rho * rho));
  return (1.0 - s) * nominal_duration;
}

struct Candidate {
  TrunkYaw trunk;
  std::vector<double> feet;
  bool feasible;
};

// The plan for target rate ω_t: trunk, feet (points 6–9) and the verification (2.31)–(2.33)
// of points 3 and 10.
Candidate evaluate(const OrientationInput& in, double target_rate) {
  const double T = in.sample_time;
  const double horizon_end = in.samples * T;
  const YawLimits& limits = in.limits;
  Candidate c{TrunkYaw(in.trunk_yaw, in.trunk_yaw_rate, in.trunk_yaw_acceleration, target_rate,
                       acceleration_phase_duration(in.trunk_yaw_rate, in.trunk_yaw_acceleration,
                                                   target_rate, in.acceleration_duration)),
              {},
              true};
  // (2.32), (2.33): the feet on the ground are at rest, so these bound the trunk itself.
  c.feasible =
      c.trunk.max_abs_rate(horizon_end) <= limits.trunk_foot_yaw_rate + kTolerance &&
      c.trunk.max_abs_acceleration(horizon_end) <= limits.trunk_foot_yaw_accel + kTolerance;

  // (2.31) for a foot of yaw `foot_yaw` on the ground over [a, b].
  auto aligned_enough = [&](double foot_yaw, double a, double b) {
    const auto range = c.trunk.yaw_range(a, b);
    return foot_yaw - range[0] <= limits.trunk_foot_yaw + kTolerance &&
           range[1] - foot_yaw <= limits.trunk_foot_yaw + kTolerance;
  };
  const double current_lift_off =
      in.steps.empty() ? horizon_end : in.steps.front().first_sample * T;
  c.feasible = c.feasible && aligned_enough(in.support_foot_yaw, 0.0, current_lift_off);

  std::array<std::optional<double>, 2> latest_yaw;  // per foot (Left, Right)
  latest_yaw[static_cast<int>(in.support_foot)] = in.support_foot_yaw;
  latest_yaw[in.support_foot == Foot::Left ? 1 : 0] = in.other_foot_yaw;
  c.feet.reserve(in.steps.size());
  for (std::size_t j = 0; j < in.steps.size(); ++j) {
    const SupportPhase& step = in.steps[j];
    double yaw = c.trunk.yaw(0.5 * (step.first_sample + step.last_sample) * T);  // point 6
    if (const auto& own = latest_yaw[static_cast<int>(step.foot)]) {  // point 7
      const double swing_start = j == 0 ? 0.0 : in.steps[j - 1].first_sample * T;
      const double swing = (step.first_sample - 1) * T - swing_start;
      if (swing <= 0.0) {
        yaw = *own;
      } else {
        const double trunk_rate = c.trunk.rate(swing_start + 0.5 * swing);
        yaw = std::clamp(yaw, *own + swing * (trunk_rate - limits.trunk_foot_yaw_rate) / 1.5,
                         *own + swing * (trunk_rate + limits.trunk_foot_yaw_rate) / 1.5);
      }
    }
    const auto& other = latest_yaw[step.foot == Foot::Left ? 1 : 0];
    if (other) {  // points 8, 9
      const double support = (step.last_sample - step.first_sample + 1) * T;
      const double apart = std::min(limits.feet_yaw, support * limits.trunk_foot_yaw_rate / 1.5);
      yaw = std::clamp(yaw, *other - apart, *other + apart);
    }
    latest_yaw[static_cast<int>(step.foot)] = yaw;
    c.feet.push_back(yaw);
    // On the ground from its touchdown (the start of the double support before its phase)
    // to its lift-off (the end of the one after).
    const double touchdown = (step.first_sample - 1) * T;
    const double lift_off = (std::min(step.last_sample, in.samples - 1) + 1) * T;
    c.feasible = c.feasible && aligned_enough(yaw, touchdown, lift_off);
  }
  return c;
}

}  // namespace

OrientationPlan plan_orientations(const OrientationInput& input) {
  validate(input);
  const YawLimits& limits = input.limits;
  const double rate_now = input.trunk_yaw_rate;
  // Points 2, 4–5: the rate limit, and the change a phase from rest may make within the
  // acceleration limit (its peak is 1.5 |Δω| / duration).
  const double max_change = limits.trunk_foot_yaw_accel * input.acceleration_duration / 1.5;
  auto bounded = [&](double rate) {
    rate = std::clamp(rate, -limits.trunk_foot_yaw_rate, limits.trunk_foot_yaw_rate);
    return std::clamp(rate, rate_now - max_change, rate_now + max_change);
  };
  const double most = bounded(input.reference_yaw_rate);
  const double least = bounded(0.0);

  // Points 3 and 10: verify, and restart with a reduced rate while a limit is violated.
  Candidate best = evaluate(input, most);
  if (!best.feasible) {
    Candidate conservative = evaluate(input, least);
    if (conservative.feasible) {
      double feasible_fraction = 0.0, infeasible_fraction = 1.0;  // of the way least → most
      for (int iteration = 0; iteration < 50; ++iteration) {
        const double fraction = 0.5 * (feasible_fraction + infeasible_fraction);
        Candidate trial = evaluate(input, least + fraction * (most - least));
        if (trial.feasible) {
          feasible_fraction = fraction;
          conservative = std::move(trial);
        } else {
          infeasible_fraction = fraction;
        }
      }
    }
    best = std::move(conservative);
  }

  OrientationPlan plan;
  const int N = input.samples;
  plan.trunk_yaw.resize(N + 1);
  plan.trunk_yaw_rate.resize(N + 1);
  plan.trunk_yaw_acceleration.resize(N + 1);
  for (int i = 0; i <= N; ++i) {
    const double t = i * input.sample_time;
    plan.trunk_yaw(i) = best.trunk.yaw(t);
    plan.trunk_yaw_rate(i) = best.trunk.rate(t);
    plan.trunk_yaw_acceleration(i) = best.trunk.acceleration(t);
  }
  plan.support_foot_yaw = std::move(best.feet);
  plan.target_yaw_rate = best.trunk.target_rate();
  plan.acceleration_end = best.trunk.phase_duration();
  plan.feasible = best.feasible;
  return plan;
}

}  // namespace stride::walking
