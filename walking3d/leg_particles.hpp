#pragma once
// The known motion of the leg particles of §4.2.1's multi-particle model (issue 17) along a 3D
// scenario's footsteps. Footstep i supports [i, i + 1) · single_support (the double supports
// are not sampled, §4.3.1); meanwhile the stance leg's particle rests above footstep i, and the
// swing leg's travels with its foot from footstep i − 1 to footstep i + 1: horizontally and in
// the surface height along the quintic from rest to rest, S(σ) = 10σ³ − 15σ⁴ + 6σ⁵, σ the phase of
// the single support, rising meanwhile by swing_height · 64 σ³ (1 − σ)³ (its apex at σ = ½; C²,
// at rest at both ends). Each particle sits leg_particle_height above its foot. Past the walked
// footsteps the stance stays on the last one and the swing foot rests where it landed.
#include <array>

#include <Eigen/Core>

#include <stride/walking3d/scenario.hpp>

namespace stride::walking3d {

struct LegParticle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero(),
                  acceleration = Eigen::Vector3d::Zero();
};

/// t / single_support, snapped to the footstep switch it is within rounding of (there both feet
/// rest): footstep i supports phases [i, i + 1).
double footstep_phase(const Scenario3d& scenario, double t);

/// The stance leg's particle (0) and the swing leg's (1) at time t ≥ 0.
std::array<LegParticle, 2> leg_particles(const Scenario3d& scenario, double t);

}  // namespace stride::walking3d
