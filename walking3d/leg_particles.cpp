#include <stride/walking3d/leg_particles.hpp>

#include <algorithm>
#include <cmath>

namespace stride::walking3d {

double footstep_phase(const Scenario3d& s, double t) {
  const double phase = t / s.gait.single_support;
  return std::abs(phase - std::round(phase)) < 1e-9 ? std::round(phase) : phase;
}

std::array<LegParticle, 2> leg_particles(const Scenario3d& s, double t) {
  const double T = s.gait.single_support;
  const double phase = footstep_phase(s, t);
  const int i = std::clamp(static_cast<int>(std::floor(phase)), 0, s.gait.steps - 1);
  const double sigma = std::clamp(phase - i, 0.0, 1.0);
  const double s2 = sigma * sigma, s3 = s2 * sigma, rest = 1.0 - sigma;
  const double S = s3 * (10.0 - 15.0 * sigma + 6.0 * s2), S_d = 30.0 * s2 * rest * rest,
               S_dd = 60.0 * sigma * (1.0 - 3.0 * sigma + 2.0 * s2);
  const double bump = 64.0 * s3 * rest * rest * rest, bump_d = 192.0 * s2 * rest * rest * (1.0 - 2.0 * sigma),
               bump_dd = 384.0 * sigma * rest * (1.0 - 5.0 * sigma + 5.0 * s2);
  const Eigen::Vector3d lift(0.0, 0.0, s.robot.leg_particle_height);
  std::array<LegParticle, 2> legs;
  legs[0].position = s.footstep(i) + lift;
  const Eigen::Vector3d from = s.footstep(i - 1), to = s.footstep(i + 1);
  legs[1].position = from + S * (to - from) + lift + Eigen::Vector3d(0.0, 0.0, s.robot.swing_height * bump);
  legs[1].velocity = (S_d * (to - from) + Eigen::Vector3d(0.0, 0.0, s.robot.swing_height * bump_d)) / T;
  legs[1].acceleration = (S_dd * (to - from) + Eigen::Vector3d(0.0, 0.0, s.robot.swing_height * bump_dd)) / (T * T);
  return legs;
}

}  // namespace stride::walking3d
