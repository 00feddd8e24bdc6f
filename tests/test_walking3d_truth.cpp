// The stairs judged by the multibody biped (issue 17): a 3D run's plan as a walk of the biped
// (walking3d/multibody_truth_3d.hpp) — the feet on their footsteps and on the leg particles'
// swing path, at rest at every footstep switch — and the point mass, the single particle with
// force edges and the multi-particle model of §4.2.1 each followed by the biped on
// stairs_biped.yaml: every leg reaches, the inverse dynamics pass their independent checks, and
// the multi-particle model, whose leg particles carry the legs' inertia, predicts the force the
// biped needs better than the models of one particle.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include <stride/walking3d/closed_loop.hpp>
#include <stride/walking3d/multibody_truth_3d.hpp>
#include <stride/walking3d/scenario.hpp>

namespace stride::walking3d {
namespace {

const std::filesystem::path kStairs = std::filesystem::path(STRIDE_SOURCE_DIR) / "scenarios" / "stairs_biped.yaml";

TEST(Walking3dTruth, TheRunBecomesAWalkOnTheFootstepsWithBothFeetAtRestAtEachSwitch) {
  const Scenario3d s = load_scenario3d(kStairs);
  const RunResult3d run = simulate_3d(s);
  ASSERT_EQ(run.end_status, "completed") << run.message;
  const walking::WalkResult walk = walk_of_run(s, run);
  ASSERT_EQ(walk.samples.size(), run.rows.size());
  const int per_step = static_cast<int>(std::lround(s.gait.single_support / (s.sample_time / s.plant_substeps)));
  for (std::size_t i = 0; i < walk.samples.size(); ++i) {
    const walking::WalkSample& w = walk.samples[i];
    const TrajectoryRow& row = run.rows[i];
    const walking::FootState& stance = w.support == walking::Support::Left ? w.left : w.right;
    const walking::FootState& swing = w.support == walking::Support::Left ? w.right : w.left;
    EXPECT_LT((stance.position - row.foot).norm(), 1e-12) << "t = " << w.t;  // on its footstep's surface
    EXPECT_TRUE(stance.velocity.isZero(0.0) && stance.acceleration.isZero(0.0)) << "t = " << w.t;
    EXPECT_EQ(w.com_height, row.com.z());
    if (static_cast<int>(i) % per_step == 0) {  // a footstep switch: the swing foot rests where it lifts off
      EXPECT_TRUE(swing.velocity.isZero(0.0) && swing.acceleration.isZero(0.0)) << "t = " << w.t;
    } else if (static_cast<int>(i) < s.gait.steps * per_step) {
      EXPECT_GT(swing.velocity.norm(), 0.0) << "t = " << w.t;
    }
  }
}

TEST(Walking3dTruth, OnTheStairsTheMultiParticleModelPredictsTheBipedsForceBest) {
  const Scenario3d base = load_scenario3d(kStairs);
  Truth3dSummary summary[3];
  const ContactModel models[3] = {ContactModel::VerticalForces, ContactModel::ForceEdges, ContactModel::MultiParticle};
  for (int m = 0; m < 3; ++m) {
    Scenario3d s = base;
    s.model = models[m];
    const RunResult3d run = simulate_3d(s);
    ASSERT_EQ(run.end_status, "completed") << model_name(s.model) << ": " << run.message;
    const Truth3dSummary& t = summary[m] = multibody_truth_3d(s, run).summary;
    std::cout << "[ info     ] " << model_name(s.model) << ": force error mean " << t.force_error_mean << " N (max "
              << t.force_error_max << "), CoP error mean " << 1e3 * t.cop_error_mean << " mm (max "
              << 1e3 * t.cop_error_max << "), true CoP margin " << 1e3 * t.truth.min_margin << " mm, unsupported "
              << t.truth.unsupported_samples << "\n";
    EXPECT_EQ(t.truth.unreachable_samples, 0) << model_name(s.model) << ": every leg reaches its foot";
    EXPECT_EQ(t.compared, t.truth.samples);
    EXPECT_LT(t.truth.cop_formula_error_max, 1e-6) << model_name(s.model) << ": (3.32) from the bodies";
    EXPECT_LT(t.truth.root_residual_max, 1e-6 * base.robot.mass * base.robot.gravity) << model_name(s.model);
    // What the biped needs is the model's force to within a tenth of its weight on average.
    EXPECT_LT(t.force_error_mean, 0.1 * base.robot.mass * base.robot.gravity) << model_name(s.model);
  }
  // The leg particles carry the legs' accelerations the others miss (measured: 13.2 N against
  // 23.1 N and 23.3 N).
  EXPECT_LT(summary[2].force_error_mean, 0.75 * summary[0].force_error_mean);
  EXPECT_LT(summary[2].force_error_mean, 0.75 * summary[1].force_error_mean);
  // Of the two edge models the multi-particle one also predicts the CoP better (18.9 mm against 22.6 mm).
  EXPECT_LT(summary[2].cop_error_mean, summary[1].cop_error_mean);
  EXPECT_GT(summary[2].truth.min_margin, 0.0) << "the biped's CoP stays inside its foot";
}

}  // namespace
}  // namespace stride::walking3d
