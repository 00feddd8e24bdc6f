#include <stride/robot/reachable_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace stride::robot {

bool ReachablePolygon::contains(const Eigen::Vector2d& d) const {
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (normals[i].dot(d) > offsets[i]) return false;
  return true;
}

bool leg_reaches(const Biped& biped, Side side, const Eigen::Vector2d& d, double height, const Eigen::Vector3d& com_offset) {
  Pose waist, ankle;
  waist.position = Eigen::Vector3d(d.x(), d.y(), height) - com_offset;
  ankle.position = -biped.leg(side).sole_offset;  // the sole's centre at the origin
  return biped.leg_ik(side, waist, ankle).status == IkStatus::Solved;
}

ReachablePolygon reachable_polygon(const Biped& biped, Side side, double low, double high, const Eigen::Vector3d& com_offset,
                                   const ReachableSetOptions& o) {
  ReachablePolygon polygon;
  polygon.height_low = low;
  polygon.height_high = high;
  std::vector<double> heights;
  for (int k = 0; k < o.heights; ++k) heights.push_back(low + (high - low) * k / std::max(1, o.heights - 1));
  const auto reachable = [&](const Eigen::Vector2d& d) {
    for (double z : heights)
      if (!leg_reaches(biped, side, d, z, com_offset)) return false;
    return true;
  };
  // The centre: the CoM position that puts the hip right above the ankle.
  const Eigen::Vector2d centre = (com_offset - biped.leg(side).hip_offset).head<2>();
  if (!reachable(centre)) {
    char text[160];
    std::snprintf(text, sizeof text, "no CoM position of the band [%.3f, %.3f] m is reachable by the %s leg", low, high,
                  std::string(to_string(side)).c_str());
    throw std::runtime_error(text);
  }
  // Each face through the farthest reachable point of its ray from the centre.
  for (int i = 0; i < o.faces; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / o.faces;
    const Eigen::Vector2d n(std::cos(angle), std::sin(angle));
    double r = 0.0;
    while (r < 1.0 && reachable(centre + (r + o.resolution) * n)) r += o.resolution;
    polygon.normals.push_back(n);
    polygon.offsets.push_back(n.dot(centre) + r);
  }
  // Between the rays the faces' corners may stick out: a pass over a grid covering the polygon
  // shrinks, for each unreachable point inside, the face nearest to it; passes repeat until one
  // finds none. Evenly spread normals keep the polygon within max rᵢ / cos(π/F) of the centre.
  for (int pass = 0; pass < 100; ++pass) {
    double radius = 0.0;
    for (std::size_t i = 0; i < polygon.normals.size(); ++i)
      radius = std::max(radius, polygon.offsets[i] - polygon.normals[i].dot(centre));
    radius /= std::cos(std::numbers::pi / o.faces);
    bool shrunk = false;
    for (double x = centre.x() - radius; x <= centre.x() + radius; x += o.resolution)
      for (double y = centre.y() - radius; y <= centre.y() + radius; y += o.resolution) {
        const Eigen::Vector2d d(x, y);
        if (!polygon.contains(d) || reachable(d)) continue;
        std::size_t nearest = 0;
        for (std::size_t i = 1; i < polygon.normals.size(); ++i)
          if (polygon.normals[i].dot(d) - polygon.offsets[i] > polygon.normals[nearest].dot(d) - polygon.offsets[nearest])
            nearest = i;
        polygon.offsets[nearest] = polygon.normals[nearest].dot(d) - o.resolution;
        shrunk = true;
      }
    if (!shrunk) return polygon;
  }
  throw std::runtime_error("reachable_polygon: the polygon did not settle in 100 passes");
}

}  // namespace stride::robot
