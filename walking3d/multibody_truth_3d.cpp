#include <stride/walking3d/multibody_truth_3d.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <stride/robot/reachable_set.hpp>
#include <stride/walking3d/leg_particles.hpp>

namespace stride::walking3d {

namespace {

walking::FootState foot_of(const LegParticle& leg, double lift) {
  walking::FootState f;
  f.position = leg.position - Eigen::Vector3d(0.0, 0.0, lift);
  f.velocity = leg.velocity;
  f.acceleration = leg.acceleration;
  return f;
}

double row_spacing(const Scenario3d& s) { return s.sample_time / s.plant_substeps; }

}  // namespace

walking::WalkResult walk_of_run(const Scenario3d& s, const RunResult3d& run) {
  walking::WalkResult walk;
  walk.samples.reserve(run.rows.size());
  for (const TrajectoryRow& row : run.rows) {
    walking::WalkSample w;
    w.t = row.t;
    const std::array<LegParticle, 2> legs = leg_particles(s, row.t);
    const int footstep = std::clamp(static_cast<int>(std::floor(footstep_phase(s, row.t))), 0, s.gait.steps - 1);
    const bool left_stance = (footstep % 2 == 0) == s.gait.first_support_left;
    w.support = left_stance ? walking::Support::Left : walking::Support::Right;
    (left_stance ? w.left : w.right) = foot_of(legs[0], s.robot.leg_particle_height);
    (left_stance ? w.right : w.left) = foot_of(legs[1], s.robot.leg_particle_height);
    for (int axis = 0; axis < 2; ++axis)
      w.com.segment<3>(3 * axis) << row.com(axis), row.velocity(axis), row.acceleration(axis);
    w.com_height = row.com.z();
    w.com_height_rate = row.velocity.z();
    w.com_height_acceleration = row.acceleration.z();
    w.cop = row.cop;
    walk.samples.push_back(w);
  }
  return walk;
}

Truth3d multibody_truth_3d(const Scenario3d& s, const RunResult3d& run) {
  if (run.rows.size() < 2) throw std::invalid_argument("multibody truth: the run has fewer than two rows");
  const walking::WalkResult walk = walk_of_run(s, run);
  robot::Biped biped;
  const Eigen::Vector3d offset = robot::load_reachable_set(walking::Reachability{}.reachable_set_file()).com_offset;
  const double dt = row_spacing(s);
  walking::TruthSettings settings;
  settings.sample_time = dt;  // one truth sample in the middle of each row's interval
  settings.difference_step = std::min(1e-3, dt / 8.0);
  Truth3d out{walking::multibody_truth(walk, dt, s.robot.gravity, offset, biped, settings), {}};
  Truth3dSummary& sum = out.summary;
  sum.truth = out.truth.summary;
  const double start = run.rows.front().t;
  for (const walking::TruthSample& t : out.truth.samples) {
    if (!t.reachable) continue;
    const std::size_t i = std::min(run.rows.size() - 1, static_cast<std::size_t>(std::floor((t.t - start) / dt)));
    const TrajectoryRow& row = run.rows[i];  // the controls held over the interval of t
    const double force = (t.force - row.grf).norm(), cop = (t.cop - row.cop).norm();
    sum.force_error_mean += force, sum.cop_error_mean += cop;
    sum.force_error_max = std::max(sum.force_error_max, force);
    sum.cop_error_max = std::max(sum.cop_error_max, cop);
    ++sum.compared;
  }
  if (sum.compared > 0) sum.force_error_mean /= sum.compared, sum.cop_error_mean /= sum.compared;
  return out;
}

}  // namespace stride::walking3d
