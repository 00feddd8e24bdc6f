#pragma once
// A 3D run judged by the multibody biped (issue 17: the point mass of §4.3.1 against the
// multi-particle model of §4.2.1 on the stairs). The run's plant rows become a walk for
// walking/multibody_truth.hpp: the waist where the model has its CoM (the point mass's CoM, the
// multi-particle model's waist particle) at the biped's fixed CoM offset, the support foot flat
// on its footstep, the swing foot on the path the multi-particle model's leg particle follows
// (walking3d/leg_particles.hpp), for either model. Per truth sample the biped's ground force and
// CoP (on the support's surface) are compared with the model's own, the rows' total contact
// force and corner-force CoP: what the plan assumed the ground gives against what the biped
// following it needs. The biped's legs must reach (leg-length realisability); a sample where
// they do not is counted and left out of the errors.
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking3d/closed_loop.hpp>
#include <stride/walking3d/scenario.hpp>

namespace stride::walking3d {

struct Truth3dSummary {
  walking::TruthSummary truth;  // of walking/multibody_truth.hpp (its cop_error_* against (3.1))
  int compared = 0;             // truth samples whose legs reach
  double force_error_mean = 0.0, force_error_max = 0.0;  // ‖F_biped − Σ f_model‖ [N]
  double cop_error_mean = 0.0, cop_error_max = 0.0;      // ‖z_biped − z_model‖ [m]
};

struct Truth3d {
  walking::MultibodyTruth truth;
  Truth3dSummary summary;
};

/// The run's rows as a walk, one sample per row (RunResult3d rows are T / plant_substeps apart).
walking::WalkResult walk_of_run(const Scenario3d& scenario, const RunResult3d& run);

/// The truth of the run on the shipped biped, with the CoM offset of its reachable set. Throws
/// std::invalid_argument for a run of fewer than two rows.
Truth3d multibody_truth_3d(const Scenario3d& scenario, const RunResult3d& run);

}  // namespace stride::walking3d
