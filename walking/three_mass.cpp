#include <stride/walking/three_mass.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace stride::walking {

Particles particles(const PlanPoint& p, double leg_height) {
  Particles q;
  q.position[0] = p.com;
  q.acceleration[0] = p.com_acceleration;
  const FootState* feet[2] = {&p.left, &p.right};
  for (int leg = 0; leg < 2; ++leg) {
    q.position[1 + leg] = feet[leg]->position + Eigen::Vector3d(0.0, 0.0, leg_height);
    q.acceleration[1 + leg] = feet[leg]->acceleration;
  }
  return q;
}

namespace {

// Calls row(Γ row [3], T entry) for the x and y rows of every truth sample whose legs reach.
template <class Row>
void for_each_row(const RecordedWalk& w, double leg_height, double g, Row&& row) {
  const WalkPlan plan(w.walk->samples, w.sample_time);
  for (const TruthSample& s : w.truth->samples) {
    if (!s.reachable) continue;
    const Particles q = particles(plan.at(s.t), leg_height);
    const Eigen::Vector2d gamma[3] = {particle_moment(q, 0, g), particle_moment(q, 1, g), particle_moment(q, 2, g)};
    for (int axis = 0; axis < 2; ++axis)
      row(Eigen::Vector3d(gamma[0](axis), gamma[1](axis), gamma[2](axis)), s.cop(axis) * s.force.z());
  }
}

}  // namespace

MassIdentification identify_masses(std::span<const RecordedWalk> walks, double leg_height, double g) {
  // (3.38): M = (ΓᵀΓ)⁻¹ ΓᵀT, accumulated row by row.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  MassIdentification result;
  for (const RecordedWalk& w : walks)
    for_each_row(w, leg_height, g, [&](const Eigen::Vector3d& gamma, double t) {
      normal.noalias() += gamma * gamma.transpose();
      rhs += t * gamma;
      ++result.rows;
    });
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  const double scale = normal.diagonal().maxCoeff();
  if (result.rows < 3 || ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * scale))
    throw std::invalid_argument("identify_masses: the walks' " + std::to_string(result.rows) +
                                " rows do not determine the three masses (the legs must move differently)");
  const Eigen::Vector3d M = ldlt.solve(rhs);
  result.model = {M(0), M(1), M(2), leg_height};
  double squared = 0.0;  // ‖ΓM − T‖², row by row (the normal equations' form cancels)
  for (const RecordedWalk& w : walks)
    for_each_row(w, leg_height, g, [&](const Eigen::Vector3d& gamma, double t) { squared += std::pow(gamma.dot(M) - t, 2); });
  result.rms_residual = std::sqrt(squared / result.rows);
  return result;
}

CopPredictionError cop_prediction_error(const ThreeMassModel& m, const RecordedWalk& w, double g) {
  CopPredictionError e;
  const WalkPlan plan(w.walk->samples, w.sample_time);
  for (const TruthSample& s : w.truth->samples) {
    if (!s.reachable) continue;
    const double one = (s.cop_plan - s.cop).norm();
    const double three = (three_mass_cop(m, particles(plan.at(s.t), m.leg_height), g) - s.cop).norm();
    e.one_mass_mean += one, e.three_mass_mean += three;
    e.one_mass_max = std::max(e.one_mass_max, one);
    e.three_mass_max = std::max(e.three_mass_max, three);
    ++e.samples;
  }
  if (e.samples > 0) e.one_mass_mean /= e.samples, e.three_mass_mean /= e.samples;
  return e;
}

}  // namespace stride::walking
