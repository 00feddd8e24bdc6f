#include <stride/walking/vertical_motion.hpp>

#include <Eigen/LU>

namespace stride::walking {

HeightState com_height_at(const GaitSchedule& gait, const VerticalMotion& vertical, double H, double T) {
  if (gait.standing() || !vertical.enabled || vertical.redirection_speed == 0.0) return {H, 0.0, 0.0};
  const double V = vertical.redirection_speed;
  const double v0 = gait.first_support() ? 0.0 : V, v1 = gait.last_support() ? 0.0 : -V;
  const double D = (gait.samples_per_support() - 1) * T, tau = gait.sample_in_support() * T;
  // q(τ) = H + v₀τ + c₃τ³ + c₄τ⁴ + c₅τ⁵ (q̈(0) = 0) with q(D) = H, q̇(D) = v₁, q̈(D) = 0.
  Eigen::Matrix3d M;
  M << D * D * D, D * D * D * D, D * D * D * D * D,  //
      3 * D * D, 4 * D * D * D, 5 * D * D * D * D,   //
      6 * D, 12 * D * D, 20 * D * D * D;
  const Eigen::Vector3d c = M.partialPivLu().solve(Eigen::Vector3d(-v0 * D, v1 - v0, 0.0));
  const double t2 = tau * tau, t3 = t2 * tau;
  return {H + v0 * tau + c(0) * t3 + c(1) * t3 * tau + c(2) * t3 * t2,
          v0 + 3 * c(0) * t2 + 4 * c(1) * t3 + 5 * c(2) * t3 * tau,
          6 * c(0) * tau + 12 * c(1) * t2 + 20 * c(2) * t3};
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
