#pragma once
// The CoP of the three-point-mass model of appendix C (3.34): a waist particle c_w where the
// one-mass model has the CoM (the waist's point at the fixed CoM offset, so that zero leg
// masses give back the point mass), and one particle per leg, `leg_height` above its foot's
// sole centre, moving with the foot. With g > 0 ((3.34) is printed with g < 0):
//   z = Σ_k m_k γ_k / Σ_k m_k (c̈_k^z + g),   γ_k = (c̈_k^z + g) c_k^{x,y} − c_k^z c̈_k^{x,y}.
#include <array>

#include <Eigen/Core>

namespace stride::walking {

struct ThreeMassModel {
  double waist_mass = 0.0, left_mass = 0.0, right_mass = 0.0;  // [kg]
  double leg_height = 0.0;  // of a leg particle above its foot's sole centre [m]
};

/// The particles' positions and accelerations (waist, left leg, right leg).
struct Particles {
  std::array<Eigen::Vector3d, 3> position, acceleration;
};

/// γ_k of (3.34) per axis (x, y) for particle k.
Eigen::Vector2d particle_moment(const Particles& particles, int k, double gravity);

/// The model's CoP (3.34).
Eigen::Vector2d three_mass_cop(const ThreeMassModel& model, const Particles& particles, double gravity);

}  // namespace stride::walking
