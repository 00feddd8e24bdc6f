#include <stride/robot/reachable_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <stride/platform/resources.hpp>

namespace stride::robot {

bool ReachablePolygon::contains(const Eigen::Vector2d& d) const {
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (normals[i].dot(d) > offsets[i]) return false;
  return true;
}

Eigen::Vector2d reachable_face_normal(int i, int faces) {
  const double angle = 2.0 * std::numbers::pi * i / faces;
  return {std::cos(angle), std::sin(angle)};
}

bool leg_reaches(const Biped& biped, Side side, const Eigen::Vector2d& d, double height, const Eigen::Vector3d& com_offset,
                 double toe_angle) {
  Pose waist;
  waist.position = Eigen::Vector3d(d.x(), d.y(), height) - com_offset;
  const Pose ankle = foot_ankle_pose(biped.leg(side), Eigen::Vector3d::Zero(), 0.0, toe_angle);
  return biped.leg_ik(side, waist, ankle).status == IkStatus::Solved;
}

ReachablePolygon reachable_polygon(const Biped& biped, Side side, double low, double high, const Eigen::Vector3d& com_offset,
                                   const ReachableSetOptions& o, double toe_angle) {
  ReachablePolygon polygon;
  polygon.height_low = low;
  polygon.height_high = high;
  std::vector<double> heights;
  for (int k = 0; k < o.heights; ++k) heights.push_back(low + (high - low) * k / std::max(1, o.heights - 1));
  const auto reachable = [&](const Eigen::Vector2d& d) {
    for (double z : heights)
      if (!leg_reaches(biped, side, d, z, com_offset, toe_angle)) return false;
    return true;
  };
  // The centre: the CoM position that puts the hip right above the ankle.
  const Pose ankle = foot_ankle_pose(biped.leg(side), Eigen::Vector3d::Zero(), 0.0, toe_angle);
  const Eigen::Vector2d centre = (ankle.position + com_offset - biped.leg(side).hip_offset).head<2>();
  if (!reachable(centre)) {
    char text[200];
    std::snprintf(text, sizeof text, "no CoM position of the band [%.3f, %.3f] m is reachable by the %s leg%s", low, high,
                  std::string(to_string(side)).c_str(), toe_angle > 0.0 ? " on its toe" : "");
    throw std::runtime_error(text);
  }
  // Each face through the farthest reachable point of its ray from the centre.
  for (int i = 0; i < o.faces; ++i) {
    const Eigen::Vector2d n = reachable_face_normal(i, o.faces);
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

const ReachableBand* ReachableSet::band_at(double height) const {
  for (const ReachableBand& band : bands)
    if (height >= band.low && (height < band.high || (&band == &bands.back() && height == band.high))) return &band;
  return nullptr;
}

ReachableSet compute_reachable_set(const Biped& biped, const std::string& model_name, const Eigen::Vector3d& com_offset,
                                   double low, double high, double band_width, double toe_angle,
                                   const ReachableSetOptions& options, const std::function<void(int, int)>& progress) {
  if (!(band_width > 0.0) || !(high > low))
    throw std::invalid_argument("compute_reachable_set: needs low < high and a positive band width");
  ReachableSet set;
  set.model = model_name;
  set.com_offset = com_offset;
  set.toe_angle = toe_angle;
  set.toe_joint = (biped.leg(Side::Left).toe_offset - biped.leg(Side::Left).sole_offset).x();
  set.options = options;
  const int total = static_cast<int>(std::lround((high - low) / band_width));
  for (int i = 0; i < total; ++i) {
    ReachableBand band;
    band.low = low + i * band_width;
    band.high = low + (i + 1) * band_width;
    try {
      for (Side side : {Side::Left, Side::Right}) {
        const int s = side == Side::Left ? 0 : 1;
        band.flat[s] = reachable_polygon(biped, side, band.low, band.high, com_offset, options);
        band.on_toe[s] = reachable_polygon(biped, side, band.low, band.high, com_offset, options, toe_angle);
      }
    } catch (const std::runtime_error&) {
      if (set.bands.empty()) throw;  // even the lowest band is out of reach
      break;                         // the legs are stretched: no higher band
    }
    set.bands.push_back(std::move(band));
    if (progress) progress(i + 1, total);
  }
  return set;
}

void save_reachable_set(const ReachableSet& set, const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out.precision(17);
  out << "# stride reachable set: the CoM polygons (3.4) of thesis §3.2 for one biped, per CoM height\n"
         "# band, leg and foot (flat or on its toe): rows n_i . d <= b_i, n_i = (cos 2 pi i/F, sin 2 pi i/F),\n"
         "# d the CoM's horizontal position in the support sole's frame [m] (robot/reachable_set.hpp).\n"
         "# Written by `stride biped reachable-set`; regenerate it when the model changes.\n";
  out << "model " << set.model << '\n'
      << "com_offset " << set.com_offset.x() << ' ' << set.com_offset.y() << ' ' << set.com_offset.z() << '\n'
      << "toe_angle " << set.toe_angle << '\n'
      << "toe_joint " << set.toe_joint << '\n'
      << "faces " << set.options.faces << '\n'
      << "resolution " << set.options.resolution << '\n'
      << "heights " << set.options.heights << '\n';
  for (const ReachableBand& band : set.bands)
    for (Side side : {Side::Left, Side::Right})
      for (bool toe : {false, true}) {
        out << "band " << band.low << ' ' << band.high << ' ' << to_string(side) << ' ' << (toe ? "toe" : "flat");
        for (double b : band.polygon(side, toe).offsets) out << ' ' << b;
        out << '\n';
      }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

ReachableSet load_reachable_set(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the reachable set " + file.string());
  ReachableSet set;
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": " + what);
  };
  bool have_faces = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "model") {
      words >> set.model;
    } else if (key == "com_offset") {
      words >> set.com_offset.x() >> set.com_offset.y() >> set.com_offset.z();
    } else if (key == "toe_angle") {
      words >> set.toe_angle;
    } else if (key == "toe_joint") {
      words >> set.toe_joint;
    } else if (key == "faces") {
      words >> set.options.faces;
      have_faces = words && set.options.faces >= 3;
      if (!have_faces) fail("faces: expected an integer >= 3");
    } else if (key == "resolution") {
      words >> set.options.resolution;
    } else if (key == "heights") {
      words >> set.options.heights;
    } else if (key == "band") {
      if (!have_faces) fail("band before faces");
      double low = 0.0, high = 0.0;
      std::string side_name, kind;
      words >> low >> high >> side_name >> kind;
      if (!words || !(high > low)) fail("band: expected LOW HIGH SIDE KIND b_1 .. b_F with LOW < HIGH");
      if (side_name != "left" && side_name != "right") fail("band: the side must be left or right, got '" + side_name + "'");
      if (kind != "flat" && kind != "toe") fail("band: the foot must be flat or toe, got '" + kind + "'");
      if (set.bands.empty() || set.bands.back().low != low) {
        if (!set.bands.empty() && std::abs(set.bands.back().high - low) > 1e-12)
          fail("band: the bands must be consecutive and ascending");
        set.bands.push_back({low, high, {}, {}});
      }
      ReachablePolygon& polygon =
          (kind == "toe" ? set.bands.back().on_toe : set.bands.back().flat)[side_name == "left" ? 0 : 1];
      polygon.height_low = low;
      polygon.height_high = high;
      for (int i = 0; i < set.options.faces; ++i) {
        double b = 0.0;
        if (!(words >> b)) fail("band: expected " + std::to_string(set.options.faces) + " offsets");
        polygon.normals.push_back(reachable_face_normal(i, set.options.faces));
        polygon.offsets.push_back(b);
      }
      std::string extra;
      if (words >> extra) fail("band: more than " + std::to_string(set.options.faces) + " offsets");
      continue;
    } else {
      fail("unknown key '" + key + "'");
    }
    if (!words) fail(key + ": malformed value");
  }
  if (set.bands.empty()) throw std::runtime_error(file.string() + ": no band");
  for (const ReachableBand& band : set.bands)
    for (int s = 0; s < 2; ++s)
      if (band.flat[s].offsets.empty() || band.on_toe[s].offsets.empty())
        throw std::runtime_error(file.string() + ": the band [" + std::to_string(band.low) + ", " +
                                 std::to_string(band.high) + ") lacks a polygon (each band needs left and right, flat and toe)");
  return set;
}

std::filesystem::path default_reachable_set() {
  return platform::resource_folder("data") / "biped" / "hrp2_like_reachable.txt";
}

}  // namespace stride::robot
