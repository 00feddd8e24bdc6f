#pragma once
// The reachable set (3.3) of §3.2 as the conservative polygons of (3.4): for a support foot at the
// origin of its frame and a band of CoM heights, the horizontal CoM positions d (in the foot's
// frame) from which that foot's leg reaches it — the waist upright, turned like the foot, at the
// CoM minus a fixed offset (the thesis' assumption) — at every height of the band. The foot is
// flat, or (§3.3, figure 3.2) turned heel up about its toe joint by the toe angle.
// Each polygon is {d : nᵢ·d ≤ bᵢ} with `faces` evenly spread normals nᵢ = (cos 2πi/F, sin 2πi/F),
// the same for every band, side and toe angle, shrunk until every point of a grid inside it is
// reachable at every checked height (so it is an inner approximation up to the grid's
// resolution).
//
// ReachableSet holds the polygons of consecutive bands for both legs, flat and on the toe: the
// constraints (3.8), (3.9), (3.17) of the walking MPC read them. Computing them takes seconds, so
// they are stored with the model (data/biped/hrp2_like_reachable.txt, written by
// `stride biped reachable-set`) and read from there.
#include <array>
#include <filesystem>
#include <functional>
#include <string>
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

/// The i-th of F evenly spread unit normals.
Eigen::Vector2d reachable_face_normal(int i, int faces);

/// Whether `side`'s leg reaches its foot with the CoM at (d, height) and the waist upright at
/// CoM − com_offset; the foot's sole centre, were it flat, at the origin (yaw 0), the foot turned
/// heel up about its toe joint by `toe_angle`.
bool leg_reaches(const Biped& biped, Side side, const Eigen::Vector2d& d, double height,
                 const Eigen::Vector3d& com_offset, double toe_angle = 0.0);

/// The polygon of a band; throws std::runtime_error if no CoM position of the band is reachable
/// (naming the band).
ReachablePolygon reachable_polygon(const Biped& biped, Side side, double height_low, double height_high,
                                   const Eigen::Vector3d& com_offset, const ReachableSetOptions& options = {},
                                   double toe_angle = 0.0);

struct ReachableBand {
  double low = 0.0, high = 0.0;            // [m]
  std::array<ReachablePolygon, 2> flat;    // index 0: left leg, 1: right leg
  std::array<ReachablePolygon, 2> on_toe;  // the foot turned by ReachableSet::toe_angle
  const ReachablePolygon& polygon(Side side, bool toe) const {
    return (toe ? on_toe : flat)[side == Side::Left ? 0 : 1];
  }
};

struct ReachableSet {
  std::string model;  // the MJCF file's name the polygons were computed for
  Eigen::Vector3d com_offset = Eigen::Vector3d::Zero();  // CoM − waist, waist frame [m]
  double toe_angle = 0.0;                                 // [rad] of the on_toe polygons
  double toe_joint = 0.0;  // the toe joint's distance ahead of the sole's centre [m]
  ReachableSetOptions options;
  std::vector<ReachableBand> bands;  // consecutive, ascending heights

  /// The band whose [low, high) holds `height` (the top band includes its high end), or null.
  const ReachableBand* band_at(double height) const;
  double lowest() const { return bands.empty() ? 0.0 : bands.front().low; }
  double highest() const { return bands.empty() ? 0.0 : bands.back().high; }
};

/// The polygons of the bands [low + i w, low + (i + 1) w) up to `high` that both legs reach, flat
/// and on the toe; bands above the first unreachable one are left out. `progress(done, total)`
/// (if set) is called after each band.
ReachableSet compute_reachable_set(const Biped& biped, const std::string& model_name, const Eigen::Vector3d& com_offset,
                                   double low, double high, double band_width, double toe_angle,
                                   const ReachableSetOptions& options = {},
                                   const std::function<void(int, int)>& progress = {});

/// The text format of data/biped/*_reachable.txt (every number to 17 digits); load throws
/// std::runtime_error naming the file and line of what is malformed.
void save_reachable_set(const ReachableSet& set, const std::filesystem::path& file);
ReachableSet load_reachable_set(const std::filesystem::path& file);

/// data/biped/hrp2_like_reachable.txt among stride's resources: the shipped biped's set.
std::filesystem::path default_reachable_set();

}  // namespace stride::robot
