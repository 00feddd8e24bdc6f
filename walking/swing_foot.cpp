#include <stride/walking/swing_foot.hpp>

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include <stride/ocp/format_number.hpp>

namespace stride::walking {

namespace {

// The quintic in τ ∈ [0, D] with q(0) = p0, q̇(0) = v0, q̈(0) = a0, q(D) = p1, q̇(D) = q̈(D) = 0.
// d, e, f follow from τ = 0 ((3.46)–(3.48)); writing C_k = c_k D^k, the conditions at τ = D
// leave [1 1 1; 3 4 5; 6 12 20] (C3, C4, C5) = (r0, r1 D, r2 D²) with the residuals
// r0 = p1 − (p0 + v0 D + a0 D²/2), r1 = −(v0 + a0 D), r2 = −a0 of the quadratic part. The
// inverse of that matrix (determinant 2) gives the rows below; expanded, they are (3.43)–(3.45).
QuinticCoefficients quintic_to_rest(double p0, double v0, double a0, double p1, double D) {
  const double r0 = p1 - (p0 + v0 * D + 0.5 * a0 * D * D);
  const double r1D = -(v0 + a0 * D) * D;
  const double r2D2 = -a0 * D * D;
  const double C3 = 10.0 * r0 - 4.0 * r1D + 0.5 * r2D2;
  const double C4 = -15.0 * r0 + 7.0 * r1D - r2D2;
  const double C5 = 6.0 * r0 - 3.0 * r1D + 0.5 * r2D2;
  const double D3 = D * D * D;
  QuinticCoefficients q;
  q << C5 / (D3 * D * D), C4 / (D3 * D), C3 / D3, 0.5 * a0, v0, p0;
  return q;
}

struct Derivatives {
  double value, rate, acceleration;
};

// Horner evaluation of (3.39)–(3.41).
Derivatives evaluate(const QuinticCoefficients& q, double tau) {
  const double value =
      ((((q(0) * tau + q(1)) * tau + q(2)) * tau + q(3)) * tau + q(4)) * tau + q(5);
  const double rate =
      (((5.0 * q(0) * tau + 4.0 * q(1)) * tau + 3.0 * q(2)) * tau + 2.0 * q(3)) * tau + q(4);
  const double acceleration =
      ((20.0 * q(0) * tau + 12.0 * q(1)) * tau + 6.0 * q(2)) * tau + 2.0 * q(3);
  return {value, rate, acceleration};
}

// The cubic a τ³ + b τ² + c τ + d in τ ∈ [0, D] from (y0, ẏ0) to (y1, 0). With B = b D²,
// A = a D³: [1 1; 2 3] (B, A) = (r0, r1 D), r0 = y1 − y0 − ẏ0 D, r1 = −ẏ0 (determinant 1).
Eigen::Vector4d cubic_to_rest(double y0, double v0, double y1, double D) {
  const double r0 = y1 - y0 - v0 * D;
  const double r1D = -v0 * D;
  const double B = 3.0 * r0 - r1D;
  const double A = -2.0 * r0 + r1D;
  return {A / (D * D * D), B / (D * D), v0, y0};
}

using ocp::format_number;

void require(bool ok, const char* function, const std::string& message) {
  if (!ok)
    throw std::invalid_argument(std::string("SwingFootTrajectory::") + function + ": " + message);
}

void require_finite(double value, const char* function, const char* what) {
  require(std::isfinite(value), function,
          std::string(what) + " is " + format_number(value) + ", needs a finite value");
}

void require_finite(const Eigen::Ref<const Eigen::VectorXd>& v, const char* function,
                    const char* what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    require(std::isfinite(v(i)), function,
            std::string(what) + "[" + std::to_string(i) + "] is " + format_number(v(i)) +
                ", needs a finite value");
}

void check_plan_inputs(const char* function, const char* time_name, double t0,
                       const Eigen::Vector2d& landing, double landing_yaw, double touchdown) {
  require_finite(t0, function, time_name);
  require_finite(landing, function, "landing position");
  require_finite(landing_yaw, function, "landing yaw");
  require_finite(touchdown, function, "touchdown time");
  require(touchdown > t0, function,
          "touchdown time " + format_number(touchdown) + " must be after the " +
              std::string(time_name) + " " + format_number(t0));
}

}  // namespace

void SwingFootTrajectory::start(const FootState& now, double t0, const Eigen::Vector2d& landing,
                                double landing_yaw, double touchdown, double step_height) {
  constexpr const char* kFunction = "start";
  require_finite(now.position, kFunction, "position");
  require_finite(now.velocity, kFunction, "velocity");
  require_finite(now.acceleration, kFunction, "acceleration");
  require_finite(now.yaw, kFunction, "yaw");
  require_finite(now.yaw_rate, kFunction, "yaw rate");
  require_finite(now.yaw_acceleration, kFunction, "yaw acceleration");
  check_plan_inputs(kFunction, "start time", t0, landing, landing_yaw, touchdown);
  require(std::isfinite(step_height) && step_height >= 0.0, kFunction,
          "step height " + format_number(step_height) + " must be finite and >= 0");
  landing_ = landing;
  landing_yaw_ = landing_yaw;
  touchdown_ = touchdown;
  step_height_ = step_height;
  lift_off_ = t0;
  plan(now, t0, 0.5 * (t0 + touchdown));
}

void SwingFootTrajectory::replan(double t, const Eigen::Vector2d& landing, double landing_yaw,
                                 double touchdown) {
  constexpr const char* kFunction = "replan";
  check_plan_inputs(kFunction, "replanning time", t, landing, landing_yaw, touchdown);
  require(t >= t0_ && t < touchdown_, kFunction,
          "time " + format_number(t) + " is outside the flight [" + format_number(t0_) + ", " +
              format_number(touchdown_) + ")");
  const FootState now = at(t);
  // Before the apex it moves with the touchdown (to the middle of the swing); once passed the
  // foot only descends.
  const double apex = t < apex_time_ ? 0.5 * (lift_off_ + touchdown) : t;
  landing_ = landing;
  landing_yaw_ = landing_yaw;
  touchdown_ = touchdown;
  plan(now, t, apex);
}

void SwingFootTrajectory::plan(const FootState& now, double t0, double apex_time) {
  initial_ = now;
  t0_ = t0;
  apex_time_ = apex_time;
  const double duration = touchdown_ - t0;
  x_ = quintic_to_rest(now.position.x(), now.velocity.x(), now.acceleration.x(), landing_.x(),
                       duration);
  y_ = quintic_to_rest(now.position.y(), now.velocity.y(), now.acceleration.y(), landing_.y(),
                       duration);
  yaw_ = cubic_to_rest(now.yaw, now.yaw_rate, landing_yaw_, duration);
  const double z0 = now.position.z(), vz0 = now.velocity.z(), az0 = now.acceleration.z();
  if (t0 < apex_time) {
    rise_ = quintic_to_rest(z0, vz0, az0, step_height_, apex_time - t0);
    descent_start_ = apex_time;
    descent_ = quintic_to_rest(step_height_, 0.0, 0.0, 0.0, touchdown_ - apex_time);
  } else {
    rise_.setZero();
    descent_start_ = t0;
    descent_ = quintic_to_rest(z0, vz0, az0, 0.0, duration);
  }
}

const QuinticCoefficients& SwingFootTrajectory::horizontal_coefficients(int axis) const {
  if (axis != 0 && axis != 1)
    throw std::out_of_range("SwingFootTrajectory::horizontal_coefficients: axis " +
                            std::to_string(axis) + " is not 0 (x) or 1 (y)");
  return axis == 0 ? x_ : y_;
}

FootState SwingFootTrajectory::at(double t) const {
  if (t < t0_) return initial_;
  FootState s;
  if (t >= touchdown_) {  // landed, at rest
    s.position << landing_, 0.0;
    s.yaw = landing_yaw_;
    return s;
  }
  const double tau = t - t0_;
  const Derivatives x = evaluate(x_, tau), y = evaluate(y_, tau);
  const Derivatives z =
      t < descent_start_ ? evaluate(rise_, tau) : evaluate(descent_, t - descent_start_);
  s.position << x.value, y.value, z.value;
  s.velocity << x.rate, y.rate, z.rate;
  s.acceleration << x.acceleration, y.acceleration, z.acceleration;
  s.yaw = ((yaw_(0) * tau + yaw_(1)) * tau + yaw_(2)) * tau + yaw_(3);
  s.yaw_rate = (3.0 * yaw_(0) * tau + 2.0 * yaw_(1)) * tau + yaw_(2);
  s.yaw_acceleration = 6.0 * yaw_(0) * tau + 2.0 * yaw_(1);
  return s;
}

}  // namespace stride::walking
