// Appendix C's three-point-mass model (issue 17): its CoP (3.34), and the identification of its
// masses (3.35)–(3.38) — exact on noise-free synthetic data, and against the multibody biped a
// better CoP prediction than the point mass's on walks it was not fitted to.
#include <gtest/gtest.h>

#include <cmath>

#include <stride/robot/biped.hpp>
#include <stride/robot/reachable_set.hpp>
#include <stride/walking/closed_loop.hpp>
#include <stride/walking/multibody_truth.hpp>
#include <stride/walking/realisability.hpp>
#include <stride/walking/scenario.hpp>
#include <stride/walking/three_mass.hpp>

namespace stride::walking {
namespace {

Scenario forward_walk(double speed) {
  Scenario s = load_scenario(std::string(STRIDE_SOURCE_DIR) + "/scenarios/walk_com_polyhedron.yaml");
  s.duration = 8.0;
  s.references = {ReferenceSegment{}, ReferenceSegment{0.8, speed, 0.0, 0.0}};
  s.pushes.clear();
  return s;
}

struct Recorded {
  WalkResult walk;
  MultibodyTruth truth;
  RecordedWalk view() const { return {&walk, &truth, 0.1}; }
};

Recorded record(double speed) {
  const Scenario s = forward_walk(speed);
  Recorded r;
  r.walk = simulate_walk(s);
  r.truth = multibody_truth(r.walk, s);
  return r;
}

TEST(ThreeMass, ZeroLegMassesGiveThePointMassCoP) {
  const Recorded r = record(0.3);
  const WalkPlan plan(r.walk.samples, 0.1);
  const ThreeMassModel point{58.0, 0.0, 0.0, 0.3};
  for (const TruthSample& s : r.truth.samples)
    EXPECT_LT((three_mass_cop(point, particles(plan.at(s.t), point.leg_height), 9.81) - s.cop_plan).norm(), 1e-12);
}

TEST(ThreeMass, IdentificationRecoversKnownMassesFromNoiseFreeData) {
  // The CoP and vertical force a three-mass robot would have along a real walk's plan.
  Recorded r = record(0.4);
  const ThreeMassModel known{41.3, 7.9, 8.6, 0.27};
  const WalkPlan plan(r.walk.samples, 0.1);
  for (TruthSample& s : r.truth.samples) {
    const Particles q = particles(plan.at(s.t), known.leg_height);
    s.cop = three_mass_cop(known, q, 9.81);
    s.force.z() = known.waist_mass * (q.acceleration[0].z() + 9.81) + known.left_mass * (q.acceleration[1].z() + 9.81) +
                  known.right_mass * (q.acceleration[2].z() + 9.81);
  }
  const RecordedWalk walks[] = {r.view()};
  const MassIdentification id = identify_masses(walks, known.leg_height, 9.81);
  EXPECT_NEAR(id.model.waist_mass, known.waist_mass, 1e-7);
  EXPECT_NEAR(id.model.left_mass, known.left_mass, 1e-7);
  EXPECT_NEAR(id.model.right_mass, known.right_mass, 1e-7);
  EXPECT_LT(id.rms_residual, 1e-6);
  EXPECT_LT(cop_prediction_error(id.model, r.view(), 9.81).three_mass_max, 1e-9);
}

TEST(ThreeMass, StandingStillDoesNotDetermineTheMasses) {
  WalkResult walk;
  for (int i = 0; i < 5; ++i) {
    WalkSample s;
    s.t = 0.1 * i;
    s.com_height = 0.814;
    s.left.position.y() = 0.1;
    s.right.position.y() = -0.1;
    walk.samples.push_back(s);
  }
  robot::Biped biped;
  const MultibodyTruth truth = multibody_truth(walk, 0.1, 9.81, Eigen::Vector3d(0, 0, 0.165), biped);
  const RecordedWalk walks[] = {{&walk, &truth, 0.1}};
  EXPECT_THROW(identify_masses(walks, 0.3, 9.81), std::invalid_argument);
}

TEST(ThreeMass, FittedToTheBipedItPredictsTheTrueCoPBetterThanThePointMass) {
  const Recorded fit[] = {record(0.2), record(0.4)};
  const Recorded held_out[] = {record(0.3), record(0.5)};
  const RecordedWalk fit_views[] = {fit[0].view(), fit[1].view()};
  // The leg particles sit at the height of a leg's CoM above the sole in the standing stance.
  const Scenario s = forward_walk(0.3);
  const RealisabilityCheck stance(robot::Biped(), s.robot);
  robot::Biped biped;
  biped.set_configuration(stance.stance());
  const double leg_height = biped.leg_com(robot::Side::Left).z();
  const MassIdentification id = identify_masses(fit_views, leg_height, s.robot.gravity);
  std::cout << "[ info     ] leg height " << leg_height << " m; fitted masses: waist " << id.model.waist_mass
            << " kg, left " << id.model.left_mass << ", right " << id.model.right_mass << " (biped: "
            << biped.total_mass() << " kg, legs " << biped.leg_mass(robot::Side::Left) << " each)\n";
  for (const Recorded* r : {&fit[0], &fit[1], &held_out[0], &held_out[1]}) {
    const CopPredictionError e = cop_prediction_error(id.model, r->view(), s.robot.gravity);
    std::cout << "[ info     ] CoP error mean / max: point mass " << e.one_mass_mean << " / " << e.one_mass_max
              << " m, three masses " << e.three_mass_mean << " / " << e.three_mass_max << " m\n";
    EXPECT_LT(e.three_mass_mean, e.one_mass_mean);
  }
}

}  // namespace
}  // namespace stride::walking
