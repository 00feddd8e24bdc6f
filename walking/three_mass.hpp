#pragma once
// The three-point-mass model of appendix C (§3.6.2) and the identification of its masses
// against the multibody truth (§3.6.3). A waist particle c_w where the one-mass model has the
// CoM (the waist's point at the fixed CoM offset, so that zero leg masses give back the point
// mass), and one particle per leg, `leg_height` above its foot's sole centre, moving with the
// foot (its quintics (3.39)–(3.48)). Its CoP (3.34), with g > 0 ((3.34) is printed with g < 0):
//   z = Σ_k m_k γ_k / Σ_k m_k (c̈_k^z + g),   γ_k = (c̈_k^z + g) c_k^{x,y} − c_k^z c̈_k^{x,y}.
// γ_k is linear in the masses' motions and z Σ f^z linear in the masses, so fitting the masses
// to the true CoP z_r and vertical force Σ f^z of recorded walks is the linear least-squares
// problem (3.35)–(3.37), two rows (x, y) per truth sample, solved by its normal equations (3.38).
#include <array>
#include <span>

#include <Eigen/Core>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/walk_plan.hpp>

namespace stride::walking {

struct ThreeMassModel {
  double waist_mass = 0.0, left_mass = 0.0, right_mass = 0.0;  // [kg]
  double leg_height = 0.0;  // of a leg particle above its foot's sole centre [m]
};

/// The particles' positions and accelerations (waist, left leg, right leg) at a plan point.
struct Particles {
  std::array<Eigen::Vector3d, 3> position, acceleration;
};
Particles particles(const PlanPoint& point, double leg_height);

/// γ_k of (3.34) per axis (x, y) for particle k.
Eigen::Vector2d particle_moment(const Particles& particles, int k, double gravity);

/// The model's CoP (3.34).
Eigen::Vector2d three_mass_cop(const ThreeMassModel& model, const Particles& particles, double gravity);

/// A walk with its truth (multibody_truth.hpp), `sample_time` its control period.
struct RecordedWalk {
  const WalkResult* walk = nullptr;
  const MultibodyTruth* truth = nullptr;
  double sample_time = 0.1;
};

struct MassIdentification {
  ThreeMassModel model;
  int rows = 0;                // two per truth sample whose legs reach
  double rms_residual = 0.0;   // of (3.35), √(‖Γ M − T‖² / rows) [N m]
};

/// (3.35)–(3.38) over the walks. Throws std::invalid_argument if the rows do not determine the
/// three masses (fewer than three, or Γ rank-deficient: e.g. no step, so both leg particles move
/// alike).
MassIdentification identify_masses(std::span<const RecordedWalk> walks, double leg_height, double gravity);

/// The CoP prediction errors ‖z − z_r‖ over a walk's truth samples whose legs reach [m]: of the
/// point mass (the plan's own CoP) and of the three-mass model.
struct CopPredictionError {
  int samples = 0;
  double one_mass_mean = 0.0, one_mass_max = 0.0, three_mass_mean = 0.0, three_mass_max = 0.0;
};
CopPredictionError cop_prediction_error(const ThreeMassModel& model, const RecordedWalk& walk, double gravity);

}  // namespace stride::walking
