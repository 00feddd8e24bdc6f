#pragma once
// The reachable set (3.3) of §3.2 as the conservative polygons of (3.4): for a support foot flat
// at the origin of its frame and a band of CoM heights, the horizontal CoM positions d (in the
// foot's frame) from which that foot's leg reaches it — the waist upright, turned like the foot,
// at the CoM minus a fixed offset (the thesis' assumption) — at every height of the band.
// Each polygon is {d : nᵢ·d ≤ bᵢ} with `faces` evenly spread normals, shrunk until every point
// of a grid inside it is reachable at every checked height (so it is an inner approximation up
// to the grid's resolution).
#include <vector>

#include <Eigen/Core>

#include <stride/robot/biped.hpp>

namespace stride::robot {

struct ReachablePolygon {
  double height_low = 0.0, height_high = 0.0;  // the CoM height band [m]
  std::vector<Eigen::Vector2d> normals;        // unit outward normals nᵢ
  std::vector<double> offsets;                 // bᵢ [m]
  bool contains(const Eigen::Vector2d& d) const;
};

struct ReachableSetOptions {
  int faces = 10;
  double resolution = 0.002;  // [m]: ray steps, grid spacing, face shrink step
  int heights = 5;            // heights checked across a band, ends included
};

/// Whether `side`'s leg reaches its foot (flat at the origin, yaw 0) with the CoM at (d, height)
/// and the waist upright at CoM − com_offset.
bool leg_reaches(const Biped& biped, Side side, const Eigen::Vector2d& d, double height,
                 const Eigen::Vector3d& com_offset);

/// The polygon of a band; throws std::runtime_error if no CoM position of the band is reachable
/// (naming the band).
ReachablePolygon reachable_polygon(const Biped& biped, Side side, double height_low, double height_high,
                                   const Eigen::Vector3d& com_offset, const ReachableSetOptions& options = {});

}  // namespace stride::robot
