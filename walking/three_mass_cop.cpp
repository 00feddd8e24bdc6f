#include <stride/walking/three_mass_cop.hpp>

namespace stride::walking {

Eigen::Vector2d particle_moment(const Particles& q, int k, double g) {
  const Eigen::Vector3d& c = q.position[static_cast<std::size_t>(k)];
  const Eigen::Vector3d& a = q.acceleration[static_cast<std::size_t>(k)];
  return (a.z() + g) * c.head<2>() - c.z() * a.head<2>();
}

Eigen::Vector2d three_mass_cop(const ThreeMassModel& m, const Particles& q, double g) {
  const double mass[3] = {m.waist_mass, m.left_mass, m.right_mass};
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  double vertical = 0.0;
  for (int k = 0; k < 3; ++k) {
    moment += mass[k] * particle_moment(q, k, g);
    vertical += mass[k] * (q.acceleration[static_cast<std::size_t>(k)].z() + g);
  }
  return moment / vertical;
}

}  // namespace stride::walking
