#include <stride/walking/scenario.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string_view>

#include <stride/robot/reachable_set.hpp>
#include <stride/walking/limits.hpp>
#include <stride/walking/yaml_reader.hpp>

namespace stride::walking {

const ReferenceSegment& Scenario::reference_at(double t) const {
  std::size_t i = 0;
  while (i + 1 < references.size() && references[i + 1].start <= t) ++i;
  return references[i];
}

std::filesystem::path Reachability::reachable_set_file() const {
  return reachable_set.empty() ? robot::default_reachable_set() : reachable_set;
}

const char* to_string(FeasibilityScheme scheme) {
  switch (scheme) {
    case FeasibilityScheme::FootPolygon: return "foot_polygon";
    case FeasibilityScheme::ComPolyhedron: return "com_polyhedron";
    case FeasibilityScheme::ComPolyhedronToes: return "com_polyhedron_toes";
  }
  return "?";
}

namespace {

using yaml::check_finite;
using yaml::check_non_negative;
using yaml::check_positive;
using yaml::describe;
using yaml::fail;
using yaml::KeyLocations;
using yaml::Reader;
using yaml::str;

// A gait phase is a whole number of samples if it is within this of one [s].
constexpr double kWholeSampleTolerance = 1e-9;

// ---- value rules, shared by load_scenario() and validate() ----

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// (2.62) needs a convex polygon, counter-clockwise, that winds around once.
void check_foot_polygon(const KeyLocations& at, const std::vector<Eigen::Vector2d>& polygon) {
  const std::string key = "robot.foot_polygon";
  const std::size_t n = polygon.size();
  if (n < 3) fail(at, key, "needs at least 3 vertices, has " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 2; ++c) {
      check_finite(at, key + "[" + std::to_string(i) + "][" + std::to_string(c) + "]",
                   polygon[i][c]);
    }
  }
  double turning = 0;  // the sum of the exterior angles: 2π for a simple convex polygon
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d incoming = polygon[i] - polygon[(i + n - 1) % n];
    const Eigen::Vector2d outgoing = polygon[(i + 1) % n] - polygon[i];
    const std::string vertex = key + "[" + std::to_string(i) + "]";
    if (incoming.norm() == 0 || outgoing.norm() == 0) {
      fail(at, vertex, "repeats a neighbouring vertex");
    }
    const double turn = cross(incoming, outgoing);
    const double tolerance = 1e-12 * incoming.norm() * outgoing.norm();
    if (turn < -tolerance) {
      fail(at, vertex,
           "the polygon turns clockwise here; it must be convex and listed counter-clockwise "
           "(2.62)");
    }
    if (turn <= tolerance) {
      fail(at, vertex,
           "lies on the line through its neighbours; the polygon must be strictly "
           "convex (drop the vertex)");
    }
    turning += std::atan2(turn, incoming.dot(outgoing));
  }
  if (std::abs(turning - 2 * std::numbers::pi) > 1e-6) {
    fail(at, key,
         "winds " + str(turning / (2 * std::numbers::pi)) +
             " times around its inside; it must be a simple convex polygon");
  }
}

void check_whole_samples(const KeyLocations& at, const std::string& key, double phase,
                         double sample_time) {
  const double samples = std::round(phase / sample_time);
  if (samples < 1 || std::abs(phase - samples * sample_time) > kWholeSampleTolerance) {
    fail(at, key,
         str(phase) + " s is not a whole number of samples of horizon.sample_time = " +
             str(sample_time) + " s (" + str(phase / sample_time) + " samples)");
  }
}

void check_values(const Scenario& s, const KeyLocations& at) {
  check_positive(at, "duration", s.duration);

  const Robot& robot = s.robot;
  check_positive(at, "robot.com_height", robot.com_height);
  check_positive(at, "robot.gravity", robot.gravity);
  check_positive(at, "robot.sole_length", robot.sole_length);
  check_positive(at, "robot.sole_width", robot.sole_width);
  check_non_negative(at, "robot.cop_margin", robot.cop_margin);
  const double half_sole = std::min(robot.sole_length, robot.sole_width) / 2;
  if (robot.cop_margin >= half_sole) {  // (2.57) would leave no room for the CoP
    fail(at, "robot.cop_margin",
         str(robot.cop_margin) +
             " m leaves no room for the CoP: it must be less than half the "
             "sole (" +
             str(half_sole) + " m) (2.57)");
  }
  check_positive(at, "robot.feet_distance", robot.feet_distance);
  check_foot_polygon(at, robot.foot_polygon);
  check_positive(at, "robot.max_foot_speed", robot.max_foot_speed);
  check_positive(at, "robot.max_trunk_foot_yaw", robot.max_trunk_foot_yaw);
  check_positive(at, "robot.max_trunk_foot_yaw_rate", robot.max_trunk_foot_yaw_rate);
  check_positive(at, "robot.max_trunk_foot_yaw_accel", robot.max_trunk_foot_yaw_accel);
  check_positive(at, "robot.max_feet_yaw", robot.max_feet_yaw);

  check_positive(at, "gait.single_support", s.gait.single_support);
  check_positive(at, "gait.double_support", s.gait.double_support);
  check_positive(at, "horizon.sample_time", s.horizon.sample_time);
  if (s.horizon.samples < 1) {
    fail(at, "horizon.samples", "must be at least 1, not " + std::to_string(s.horizon.samples));
  }
  // Sizes before anything is allocated (limits.hpp).
  if (s.horizon.samples > kMaxHorizonSamples) {
    fail(at, "horizon.samples",
         std::to_string(s.horizon.samples) + " is more than stride's limit of " +
             std::to_string(kMaxHorizonSamples) +
             " (the condensed QP's dense matrices grow with its square; walking/limits.hpp)");
  }
  if (const double samples = s.duration / s.horizon.sample_time; samples > kMaxRunSamples) {
    fail(at, "duration",
         str(s.duration) + " s is " + str(samples) + " samples of horizon.sample_time = " +
             str(s.horizon.sample_time) + " s, more than stride's limit of " + str(kMaxRunSamples) +
             " per run");
  }
  check_whole_samples(at, "gait.single_support", s.gait.single_support, s.horizon.sample_time);
  check_whole_samples(at, "gait.double_support", s.gait.double_support, s.horizon.sample_time);
  check_whole_samples(at, "duration", s.duration, s.horizon.sample_time);
  yaml::check_pendulum_time_constant(at, {"robot.com_height", robot.com_height, Robot{}.com_height},
                                     {"robot.gravity", robot.gravity, Robot{}.gravity},
                                     {"horizon.sample_time", s.horizon.sample_time, Horizon{}.sample_time});
  // (2.29) compares positions two steps apart: the horizon must reach beyond them.
  if (const long two_steps = std::lround(2 * (s.gait.single_support + s.gait.double_support) / s.horizon.sample_time);
      s.weights.mean_velocity > 0 && s.horizon.samples <= two_steps) {
    fail(at, "weights.mean_velocity",
         "the two-step mean velocity (2.29) needs a horizon longer than two steps (horizon.samples > " +
             std::to_string(two_steps) + ", §2.3.2 uses 4 steps)");
  }
  check_positive(at, "gait.start_delay", s.gait.start_delay);
  if (s.gait.steps_before_stop < 0)
    fail(at, "gait.steps_before_stop", "must be at least 0, not " + std::to_string(s.gait.steps_before_stop));
  check_whole_samples(at, "gait.start_delay", s.gait.start_delay, s.horizon.sample_time);
  // The walking MPC samples the CoP constraints once per double support (§2.5.1).
  if (std::abs(s.gait.double_support - s.horizon.sample_time) > 1e-9 * s.horizon.sample_time) {
    fail(at, "gait.double_support",
         "must equal horizon.sample_time (" + std::to_string(s.horizon.sample_time) +
             " s): the walking MPC constrains the CoP at the samples that end a double support "
             "(§2.5.1)");
  }

  check_non_negative(at, "vertical.redirection_speed", s.vertical.redirection_speed);
  if (s.three_mass.enabled) {
    check_positive(at, "three_mass.waist_mass", s.three_mass.waist_mass);
    check_non_negative(at, "three_mass.leg_mass", s.three_mass.leg_mass);
    check_positive(at, "three_mass.leg_height", s.three_mass.leg_height);
  }
  check_non_negative(at, "weights.velocity", s.weights.velocity);
  check_non_negative(at, "weights.jerk", s.weights.jerk);
  check_non_negative(at, "weights.cop_centring", s.weights.cop_centring);
  check_non_negative(at, "weights.mean_velocity", s.weights.mean_velocity);

  check_non_negative(at, "controller.baseline_cop_weight", s.controller.baseline_cop_weight);
  check_non_negative(at, "controller.soft_constraint_penalty",
                     s.controller.soft_constraint_penalty);
  check_non_negative(at, "controller.capture_margin", s.controller.capture_margin);
  // The standing CoP region (2.57) spans both soles sideways: its length is the narrower side.
  const double standing_half_length = 0.5 * robot.sole_length - robot.cop_margin;
  if (s.controller.capture_margin >= standing_half_length) {
    fail(at, "controller.capture_margin",
         str(s.controller.capture_margin) +
             " m leaves no room for the capture point of a standing robot: it must be less "
             "than half the sole length minus robot.cop_margin (" +
             str(standing_half_length) + " m)");
  }
  if (s.controller.max_qp_iterations < 1) {
    fail(at, "controller.max_qp_iterations",
         "must be at least 1, not " + std::to_string(s.controller.max_qp_iterations));
  }

  if (s.references.empty()) fail(at, "references", "needs at least one segment");
  for (std::size_t i = 0; i < s.references.size(); ++i) {
    const ReferenceSegment& segment = s.references[i];
    const std::string start_key = at.item_key("references", i, "start");
    check_finite(at, start_key, segment.start);
    check_finite(at, at.item_key("references", i, "vx"), segment.vx);
    check_finite(at, at.item_key("references", i, "vy"), segment.vy);
    check_finite(at, at.item_key("references", i, "wz"), segment.wz);
    if (i == 0 && segment.start != 0) {
      fail(at, start_key, "the first segment must start at 0 s, not " + str(segment.start));
    }
    if (i > 0 && segment.start <= s.references[i - 1].start) {
      fail(at, start_key,
           str(segment.start) + " s does not come after the previous segment's start (" +
               str(s.references[i - 1].start) + " s); list the segments in time order, once each");
    }
    if (segment.start > s.duration) {
      fail(at, start_key,
           str(segment.start) + " s is after the end of the scenario (duration " + str(s.duration) +
               " s)");
    }
  }

  for (std::size_t i = 0; i < s.pushes.size(); ++i) {
    const Push& push = s.pushes[i];
    const std::string key = "pushes[" + std::to_string(i) + "]";
    check_finite(at, key + ".time", push.time);
    check_finite(at, key + ".dvx", push.dvx);
    check_finite(at, key + ".dvy", push.dvy);
    if (push.time < 0 || push.time > s.duration) {
      fail(at, key + ".time",
           str(push.time) + " s is outside the scenario [0, " + str(s.duration) + "] s");
    }
    if (i > 0 && push.time < s.pushes[i - 1].time) {
      fail(at, key + ".time",
           str(push.time) + " s comes before the previous push (" + str(s.pushes[i - 1].time) +
               " s); list the pushes in time order");
    }
  }
}

// ---- warnings: legal, but not what the robot will do ----

void append_warnings(Scenario& s, const KeyLocations& at) {
  const double step_period = s.gait.single_support + s.gait.double_support;
  double max_x = -INFINITY, min_x = INFINITY, max_y = -INFINITY, min_y = INFINITY;
  for (const Eigen::Vector2d& p : s.robot.foot_polygon) {
    max_x = std::max(max_x, p.x()), min_x = std::min(min_x, p.x());
    max_y = std::max(max_y, p.y()), min_y = std::min(min_y, p.y());
  }
  // One step per step period advances the feet by at most the polygon's x extent (2.62).
  const double forward_cap = std::max(max_x, 0.0) / step_period;
  const double backward_cap = std::max(-min_x, 0.0) / step_period;
  // Sideways, one step out of two only brings the feet back together (no crossing legs): two
  // step periods gain (max |y| − min |y|) of the polygon, §2.3.2.
  const double far_y = std::max(std::abs(max_y), std::abs(min_y));
  const double near_y =
      (min_y <= 0 && max_y >= 0) ? 0.0 : std::min(std::abs(max_y), std::abs(min_y));
  const double lateral_cap = (far_y - near_y) / (2 * step_period);
  // Consecutive feet differ by the trunk's rotation over one step period (2.30), which the
  // self-collision limit |θ_left − θ_right| ≤ max_feet_yaw bounds.
  const double yaw_rate_cap = s.robot.max_feet_yaw / step_period;

  // A reference at a cap (up to rounding) is fine.
  auto exceeds = [](double value, double cap) { return std::abs(value) > cap + 1e-9; };
  auto warn_speed = [&](const std::string& key, double value, double cap) {
    s.warnings.push_back(at.prefix(key) + key + ": " + str(std::abs(value)) + " m/s exceeds the " +
                         str(cap) +
                         " m/s the foot polygon allows; the robot will walk as fast as its feet "
                         "allow");
  };
  for (std::size_t i = 0; i < s.references.size(); ++i) {
    const ReferenceSegment& segment = s.references[i];
    const double vx_cap = segment.vx >= 0 ? forward_cap : backward_cap;
    if (exceeds(segment.vx, vx_cap)) warn_speed(at.item_key("references", i, "vx"), segment.vx, vx_cap);
    if (exceeds(segment.vy, lateral_cap)) {
      warn_speed(at.item_key("references", i, "vy"), segment.vy, lateral_cap);
    }
    if (exceeds(segment.wz, yaw_rate_cap)) {
      const std::string key = at.item_key("references", i, "wz");
      s.warnings.push_back(at.prefix(key) + key + ": " + str(std::abs(segment.wz)) +
                           " rad/s exceeds the " + str(yaw_rate_cap) +
                           " rad/s robot.max_feet_yaw allows per step period; the robot will "
                           "turn as fast as its feet allow");
    }
  }
  // (2.29) compares positions two steps apart; the thesis needs four steps of horizon for it.
  const double horizon_length = s.horizon.samples * s.horizon.sample_time;
  if (s.weights.mean_velocity > 0 && horizon_length < 4 * step_period - kWholeSampleTolerance) {
    s.warnings.push_back(at.prefix("horizon.samples") + "horizon.samples: the horizon (" +
                         str(horizon_length) + " s) is shorter than the four steps (" +
                         str(4 * step_period) + " s) the mean velocity term (2.29) needs");
  }
}

// ---- reading YAML ----
Eigen::Vector2d read_point(Reader& r, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 2) {
    const std::string got =
        node.IsSequence() ? std::to_string(node.size()) + " numbers" : describe(node);
    r.fail(key, "expected a point [x, y], got " + got);
  }
  return {r.number(node[0], key + "[0]"), r.number(node[1], key + "[1]")};
}

void read_robot(Reader& r, const YAML::Node& node, Robot& robot) {
  r.map(node, "robot",
        {{"com_height", r.into(robot.com_height)},
         {"gravity", r.into(robot.gravity)},
         {"sole_length", r.into(robot.sole_length)},
         {"sole_width", r.into(robot.sole_width)},
         {"cop_margin", r.into(robot.cop_margin)},
         {"feet_distance", r.into(robot.feet_distance)},
         {"foot_polygon",
          [&](const YAML::Node& v, const std::string& key) {
            if (v.IsNull()) r.fail(key, "expected a list of points [x, y], got nothing");
            robot.foot_polygon.clear();
            r.list(v, key, [&](const YAML::Node& point, const std::string& point_key) {
              robot.foot_polygon.push_back(read_point(r, point, point_key));
            });
          }},
         {"max_foot_speed", r.into(robot.max_foot_speed)},
         {"max_trunk_foot_yaw", r.into(robot.max_trunk_foot_yaw)},
         {"max_trunk_foot_yaw_rate", r.into(robot.max_trunk_foot_yaw_rate)},
         {"max_trunk_foot_yaw_accel", r.into(robot.max_trunk_foot_yaw_accel)},
         {"max_feet_yaw", r.into(robot.max_feet_yaw)}});
}

void read_references(Reader& r, const YAML::Node& node, const std::string& key,
                     std::vector<ReferenceSegment>& references) {
  if (node.IsNull()) return;  // keep the default zero reference
  references.clear();
  r.list(node, key, [&](const YAML::Node& item, const std::string& item_key) {
    ReferenceSegment segment;
    bool has_start = false;
    r.map(item, item_key,
          {{"start",
            [&](const YAML::Node& v, const std::string& k) {
              segment.start = r.number(v, k);
              has_start = true;
            }},
           {"vx", r.into(segment.vx)},
           {"vy", r.into(segment.vy)},
           {"wz", r.into(segment.wz)}});
    if (!has_start) r.fail(item_key, "missing key 'start' (the time the segment begins, in s)");
    references.push_back(segment);
  });
  if (references.empty()) {
    r.fail(key, "needs at least one segment (leave the key out for a zero reference)");
  }
}

void read_pushes(Reader& r, const YAML::Node& node, const std::string& key,
                 std::vector<Push>& pushes) {
  r.list(node, key, [&](const YAML::Node& item, const std::string& item_key) {
    Push push;
    bool has_time = false;
    r.map(item, item_key,
          {{"time",
            [&](const YAML::Node& v, const std::string& k) {
              push.time = r.number(v, k);
              has_time = true;
            }},
           {"dvx", r.into(push.dvx)},
           {"dvy", r.into(push.dvy)}});
    if (!has_time) r.fail(item_key, "missing key 'time' (when the push happens, in s)");
    pushes.push_back(push);
  });
}

void read_scenario(Reader& r, const YAML::Node& root, Scenario& s) {
  r.map(root, "",
        {{"name", [&](const YAML::Node& v, const std::string& k) { s.name = r.text(v, k); }},
         {"duration", r.into(s.duration)},
         {"robot", [&](const YAML::Node& v, const std::string&) { read_robot(r, v, s.robot); }},
         {"gait",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"single_support", r.into(s.gait.single_support)},
                   {"double_support", r.into(s.gait.double_support)},
                   {"start_delay", r.into(s.gait.start_delay)},
                   {"steps_before_stop", r.into(s.gait.steps_before_stop)},
                   {"first_step", [&](const YAML::Node& f, const std::string& fk) {
                      s.gait.first_step_right = r.choice(f, fk, {"left", "right"}) == 1;
                    }}});
          }},
         {"horizon",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"sample_time", r.into(s.horizon.sample_time)},
                   {"samples", r.into(s.horizon.samples)}});
          }},
         {"weights",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"velocity", r.into(s.weights.velocity)},
                   {"jerk", r.into(s.weights.jerk)},
                   {"cop_centring", r.into(s.weights.cop_centring)},
                   {"mean_velocity", r.into(s.weights.mean_velocity)}});
          }},
         {"controller",
          [&](const YAML::Node& v, const std::string& k) {
            ControllerOptions& c = s.controller;
            r.map(v, k,
                  {{"cop_mode",
                    [&](const YAML::Node& m, const std::string& mk) {
                      c.cop_mode = r.choice(m, mk, {"free", "foot_centres"}) == 0
                                       ? CopMode::Free
                                       : CopMode::FootCentres;
                    }},
                   {"baseline_cop_weight", r.into(c.baseline_cop_weight)},
                   {"warm_start", r.into(c.warm_start)},
                   {"prepare_phases", r.into(c.prepare_phases)},
                   {"soft_constraint_penalty", r.into(c.soft_constraint_penalty)},
                   {"max_qp_iterations", r.into(c.max_qp_iterations)},
                   {"capture_margin", r.into(c.capture_margin)}});
          }},
         {"vertical",
          [&](const YAML::Node& v, const std::string& k) {
            s.vertical.enabled = true;
            r.map(v, k, {{"redirection_speed", r.into(s.vertical.redirection_speed)}});
          }},
         {"three_mass",
          [&](const YAML::Node& v, const std::string& k) {
            s.three_mass.enabled = true;
            r.map(v, k,
                  {{"waist_mass", r.into(s.three_mass.waist_mass)},
                   {"leg_mass", r.into(s.three_mass.leg_mass)},
                   {"leg_height", r.into(s.three_mass.leg_height)}});
          }},
         {"reachability",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"constraints",
                    [&](const YAML::Node& c, const std::string& ck) {
                      s.reachability.constraints = static_cast<FeasibilityScheme>(
                          r.choice(c, ck, {"foot_polygon", "com_polyhedron", "com_polyhedron_toes"}));
                    }},
                   {"reachable_set", [&](const YAML::Node& f, const std::string& fk) {
                      s.reachability.reachable_set = r.text(f, fk);
                      if (s.reachability.reachable_set.is_relative() && !s.source.empty())
                        s.reachability.reachable_set = s.source.parent_path() / s.reachability.reachable_set;
                    }}});
          }},
         {"references", [&](const YAML::Node& v,
                            const std::string& k) { read_references(r, v, k, s.references); }},
         {"pushes",
          [&](const YAML::Node& v, const std::string& k) { read_pushes(r, v, k, s.pushes); }}});
}

}  // namespace

namespace {

// Puts `value` at `key` ("a.b[2].c") into the document.
void apply_override(YAML::Node root, const std::filesystem::path& file, const ScenarioOverride& o) {
  const auto fail_override = [&](const std::string& why) {
    throw ScenarioError(file.string() + ": override " + o.key + "=" + o.value + ": " + why);
  };
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    fail_override(std::string("the value is not YAML: ") + e.what());
  }
  if (o.key.empty()) fail_override("empty key");
  YAML::Node node = root;
  std::size_t at = 0;
  while (at < o.key.size()) {
    const bool index = o.key[at] == '[';
    const std::size_t end = index ? o.key.find(']', at) : o.key.find_first_of(".[", at);
    if (index && end == std::string::npos) fail_override("a '[' without ']'");
    const std::string part = index ? o.key.substr(at + 1, end - at - 1) : o.key.substr(at, end - at);
    at = end == std::string::npos ? o.key.size() : end + (index ? 1 : 0);
    if (at < o.key.size() && o.key[at] == '.') ++at;
    const bool last = at >= o.key.size();
    if (index) {
      std::size_t i = 0;
      const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), i);
      if (ec != std::errc() || ptr != part.data() + part.size()) fail_override("'[" + part + "]' is not a list index");
      if (!node.IsSequence() || i >= node.size())
        fail_override("the file has no item [" + part + "] there (" + std::to_string(node.IsSequence() ? node.size() : 0) + " items)");
      if (last) {
        node[i] = value;
        return;
      }
      node.reset(node[i]);
      continue;
    }
    if (part.empty()) fail_override("an empty key segment");
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    if (!node.IsMap()) fail_override("'" + part + "' lies inside a value that is not a map");
    if (last) {
      node[part] = value;
      return;
    }
    if (!node[part]) node[part] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[part]);
  }
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file) { return load_scenario(file, {}); }

std::string scenario_yaml(const std::filesystem::path& file, const std::vector<ScenarioOverride>& overrides) {
  YAML::Node root = yaml::load_document(file);
  if (!overrides.empty() && root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const ScenarioOverride& o : overrides) apply_override(root, file, o);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<ScenarioOverride>& overrides) {
  YAML::Node root = yaml::load_document(file);
  if (!overrides.empty() && root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const ScenarioOverride& o : overrides) apply_override(root, file, o);

  Scenario scenario;
  scenario.source = file;
  scenario.name = file.stem().string();
  KeyLocations at(file);
  at.record("", root.Mark());
  Reader reader(at);
  if (!root.IsNull() && !root.IsMap()) {
    reader.fail("",
                "expected a map of sections (name, duration, robot, gait, horizon, weights, "
                "controller, vertical, three_mass, reachability, references, pushes), got " +
                    describe(root));
  }
  try {
    read_scenario(reader, root, scenario);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks node types first
    throw ScenarioError(file.string() + ": " + e.what());
  }
  yaml::check_plain_name(at, scenario.name);

  // A file may let the first segment start later than 0: the robot then stands still until it.
  std::vector<ReferenceSegment>& references = scenario.references;
  if (!references.empty() && std::isfinite(references.front().start) &&
      references.front().start > 0) {
    references.insert(references.begin(), ReferenceSegment{});
    at.set_index_offset("references", 1);
  }

  check_values(scenario, at);
  append_warnings(scenario, at);
  if (root.IsNull())
    scenario.warnings.insert(scenario.warnings.begin(),
                             file.string() + ": the file is empty: running the default scenario");
  return scenario;
}

void validate(const Scenario& scenario) {
  check_values(scenario, KeyLocations{});
}

}  // namespace stride::walking
