#include <stride/walking/vertical_motion.hpp>

namespace stride::walking {

HeightState com_height_at(const GaitSchedule& gait, const VerticalMotion& vertical, double H, double T) {
  if (gait.standing() || !vertical.enabled || vertical.redirection_speed == 0.0) return {H, 0.0, 0.0};
  const double V = vertical.redirection_speed;
  const double v0 = gait.first_support() ? 0.0 : V, v1 = gait.last_support() ? 0.0 : -V;
  // q(τ) = H + D (v₀ σ + a σ³ + b σ⁴ + c σ⁵), σ = τ/D: q̈(0) = 0, and q(D) = H, q̇(D) = v₁,
  // q̈(D) = 0 give a = −6v₀ − 4v₁, b = 8v₀ + 7v₁, c = −3v₀ − 3v₁.
  const double D = (gait.samples_per_support() - 1) * T, sigma = gait.sample_in_support() * T / D;
  const double a = -6 * v0 - 4 * v1, b = 8 * v0 + 7 * v1, c = -3 * v0 - 3 * v1;
  const double s2 = sigma * sigma, s3 = s2 * sigma;
  return {H + D * (v0 * sigma + a * s3 + b * s3 * sigma + c * s3 * s2),
          v0 + 3 * a * s2 + 4 * b * s3 + 5 * c * s3 * sigma,
          (6 * a * sigma + 12 * b * s2 + 20 * c * s3) / D};
}

void preview_com_height(const GaitSchedule& gait, bool reference_is_zero, const VerticalMotion& vertical, double H,
                        double T, Eigen::Ref<Eigen::VectorXd> height, Eigen::Ref<Eigen::VectorXd> acceleration) {
  GaitSchedule ahead = gait;  // a copy, advanced as the preview assumes
  for (Eigen::Index k = 0; k < height.size(); ++k) {
    ahead.advance(reference_is_zero);
    const HeightState z = com_height_at(ahead, vertical, H, T);
    height(k) = z.position;
    acceleration(k) = z.acceleration;
  }
}

}  // namespace stride::walking
