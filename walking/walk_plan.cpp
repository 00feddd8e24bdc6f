#include <stride/walking/walk_plan.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stride::walking {

namespace {

// The quintic on [0, T] through (y0, v0, a0) at 0 and (y1, v1, a1) at T, at τ: its value,
// first and second derivative. In s = τ/T with the Hermite basis of position, velocity and
// acceleration at both ends.
struct Hermite {
  double h[3][2];  // basis values: [derivative order][end] for position
  double v[3][2];  // for velocity (times T)
  double a[3][2];  // for acceleration (times T²)
  double T;

  Hermite(double tau, double T_) : T(T_) {
    const double s = tau / T, s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    // Value, d/ds, d²/ds² of each basis function.
    const double p0[3] = {1 - 10 * s3 + 15 * s4 - 6 * s5, -30 * s2 + 60 * s3 - 30 * s4, -60 * s + 180 * s2 - 120 * s3};
    const double p1[3] = {10 * s3 - 15 * s4 + 6 * s5, 30 * s2 - 60 * s3 + 30 * s4, 60 * s - 180 * s2 + 120 * s3};
    const double q0[3] = {s - 6 * s3 + 8 * s4 - 3 * s5, 1 - 18 * s2 + 32 * s3 - 15 * s4, -36 * s + 96 * s2 - 60 * s3};
    const double q1[3] = {-4 * s3 + 7 * s4 - 3 * s5, -12 * s2 + 28 * s3 - 15 * s4, -24 * s + 84 * s2 - 60 * s3};
    const double r0[3] = {0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, s - 4.5 * s2 + 6 * s3 - 2.5 * s4,
                          1 - 9 * s + 18 * s2 - 10 * s3};
    const double r1[3] = {0.5 * s3 - s4 + 0.5 * s5, 1.5 * s2 - 4 * s3 + 2.5 * s4, 3 * s - 12 * s2 + 10 * s3};
    for (int d = 0; d < 3; ++d) {
      h[d][0] = p0[d], h[d][1] = p1[d];
      v[d][0] = q0[d], v[d][1] = q1[d];
      a[d][0] = r0[d], a[d][1] = r1[d];
    }
  }

  // Derivative `d` (0, 1, 2) with respect to τ.
  double operator()(int d, double y0, double v0, double a0, double y1, double v1, double a1) const {
    const double scale = d == 0 ? 1.0 : d == 1 ? 1.0 / T : 1.0 / (T * T);
    return scale * (h[d][0] * y0 + h[d][1] * y1 + T * (v[d][0] * v0 + v[d][1] * v1) +
                    T * T * (a[d][0] * a0 + a[d][1] * a1));
  }

  void apply(double y0, double v0, double a0, double y1, double v1, double a1, double& y, double& yd,
             double& ydd) const {
    y = (*this)(0, y0, v0, a0, y1, v1, a1);
    yd = (*this)(1, y0, v0, a0, y1, v1, a1);
    ydd = (*this)(2, y0, v0, a0, y1, v1, a1);
  }
};

// On the ground under it (flat or a stair's surface) over the interval: at rest, and in the same
// place, at both its ends.
bool resting_on_ground(const FootState& a, const FootState& b) {
  return a.velocity.isZero(0.0) && a.acceleration.isZero(0.0) && b.velocity.isZero(0.0) &&
         b.acceleration.isZero(0.0) && a.position == b.position;
}

FootState interpolate(const Hermite& H, const FootState& a, const FootState& b) {
  FootState f;
  for (int i = 0; i < 3; ++i)
    H.apply(a.position(i), a.velocity(i), a.acceleration(i), b.position(i), b.velocity(i), b.acceleration(i),
            f.position(i), f.velocity(i), f.acceleration(i));
  H.apply(a.yaw, a.yaw_rate, a.yaw_acceleration, b.yaw, b.yaw_rate, b.yaw_acceleration, f.yaw, f.yaw_rate,
          f.yaw_acceleration);
  H.apply(a.toe_angle, a.toe_rate, a.toe_acceleration, b.toe_angle, b.toe_rate, b.toe_acceleration, f.toe_angle,
          f.toe_rate, f.toe_acceleration);
  return f;
}

}  // namespace

WalkPlan::WalkPlan(const std::vector<WalkSample>& samples, double sample_time)
    : samples_(samples), sample_time_(sample_time) {
  if (samples.size() < 2) throw std::invalid_argument("a walk plan needs at least two samples");
  if (!(sample_time > 0.0)) throw std::invalid_argument("a walk plan needs a positive sample time");
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (std::abs(samples[i].t - samples[i - 1].t - sample_time) > 1e-9 * sample_time)
      throw std::invalid_argument("the walk's samples are not " + std::to_string(sample_time) + " s apart at t = " +
                                  std::to_string(samples[i].t));
}

PlanPoint WalkPlan::at(double t) const {
  t = std::clamp(t, start_time(), end_time());
  const auto last = static_cast<double>(samples_.size() - 2);
  const auto i = static_cast<std::size_t>(std::clamp(std::floor((t - start_time()) / sample_time_), 0.0, last));
  const WalkSample& a = samples_[i];
  const WalkSample& b = samples_[i + 1];
  const Hermite H(t - a.t, sample_time_);
  PlanPoint p;
  p.t = t;
  for (int axis = 0; axis < 2; ++axis)
    H.apply(a.com(3 * axis), a.com(3 * axis + 1), a.com(3 * axis + 2), b.com(3 * axis), b.com(3 * axis + 1),
            b.com(3 * axis + 2), p.com(axis), p.com_velocity(axis), p.com_acceleration(axis));
  H.apply(a.com_height, a.com_height_rate, a.com_height_acceleration, b.com_height, b.com_height_rate,
          b.com_height_acceleration, p.com(2), p.com_velocity(2), p.com_acceleration(2));
  H.apply(a.trunk_yaw, a.trunk_yaw_rate, a.trunk_yaw_acceleration, b.trunk_yaw, b.trunk_yaw_rate,
          b.trunk_yaw_acceleration, p.trunk_yaw, p.trunk_yaw_rate, p.trunk_yaw_acceleration);
  p.left = interpolate(H, a.left, b.left);
  p.right = interpolate(H, a.right, b.right);
  p.left_on_ground = resting_on_ground(a.left, b.left);
  p.right_on_ground = resting_on_ground(a.right, b.right);
  return p;
}

}  // namespace stride::walking
