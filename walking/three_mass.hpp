#pragma once
// The identification of the three-point-mass model of appendix C (walking/three_mass_cop.hpp)
// against the multibody truth (§3.6.3), its leg particles moving with the feet of a walk's plan.
// γ_k is linear in the masses' motions and z Σ f^z linear in the masses, so fitting the masses
// to the true CoP z_r and vertical force Σ f^z of recorded walks is the linear least-squares
// problem (3.35)–(3.37), two rows (x, y) per truth sample, solved by its normal equations (3.38).
#include <span>

#include <Eigen/Core>

#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/three_mass_cop.hpp>
#include <stride/walking/walk_plan.hpp>

namespace stride::walking {

/// The particles (waist, left leg, right leg) at a plan point.
Particles particles(const PlanPoint& point, double leg_height);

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
