#include <stride/walking3d/scenario.hpp>

#include <algorithm>
#include <cmath>

#include <stride/walking/limits.hpp>
#include <stride/walking/yaml_reader.hpp>

namespace stride::walking3d {

namespace yaml = walking::yaml;

std::string_view model_name(ContactModel model) {
  switch (model) {
    case ContactModel::VerticalForces: return "point_mass_3d";
    case ContactModel::ForceEdges: return "contact_force_edges";
    case ContactModel::Accelerations: return "point_mass_acceleration_3d";
    case ContactModel::MultiParticle: return "multi_particle";
  }
  return "unknown";
}

int Scenario3d::samples_per_step() const {
  return static_cast<int>(std::lround(gait.single_support / sample_time));
}

Eigen::Vector3d Scenario3d::footstep(int i) const {
  const double side = ((i % 2 == 0) == gait.first_support_left) ? 1.0 : -1.0;
  double height = 0.0;
  if (!step_heights.empty())
    height = step_heights[static_cast<std::size_t>(std::clamp<int>(i, 0, static_cast<int>(step_heights.size()) - 1))];
  return {i * gait.step_length, side * 0.5 * gait.step_width, height};
}

int Scenario3d::standing_samples() const {
  return static_cast<int>(std::lround(gait.stand / sample_time));
}

int Scenario3d::support_of_sample(int j) const {
  return std::min(j / samples_per_step(), gait.steps - 1);
}

namespace {

// RK4 steps per stage are traced into one graph: beyond this, the JIT would compile for hours.
constexpr int kMaxErkSubsteps = 100;

using yaml::check_non_negative;
using yaml::check_positive;
using yaml::fail;
using yaml::KeyLocations;
using yaml::Reader;
using yaml::str;

// The CoM above the middle of the feet `stance` and `other`, with the leg to `stance` at l0.
Eigen::Vector3d com_between(const Eigen::Vector3d& stance, const Eigen::Vector3d& other, double l0) {
  const Eigen::Vector2d mid = 0.5 * (stance.head<2>() + other.head<2>());
  const double horizontal = (mid - stance.head<2>()).norm();
  return {mid.x(), mid.y(), stance.z() + std::sqrt(std::max(l0 * l0 - horizontal * horizontal, 0.0))};
}

void check_values(const Scenario3d& s, const KeyLocations& at) {
  const Robot& r = s.robot;
  check_positive(at, "robot.mass", r.mass);
  check_positive(at, "robot.gravity", r.gravity);
  check_positive(at, "robot.leg_length", r.leg_length);
  check_positive(at, "robot.foot_length", r.foot_length);
  check_positive(at, "robot.foot_width", r.foot_width);
  check_positive(at, "robot.max_force_factor", r.max_force_factor);
  check_positive(at, "robot.friction", r.friction);
  check_positive(at, "robot.min_leg_length", r.min_leg_length);
  check_positive(at, "robot.max_leg_length", r.max_leg_length);
  if (!(r.min_leg_length < r.leg_length && r.leg_length < r.max_leg_length))
    fail(at, "robot.leg_length", "must lie between robot.min_leg_length (" + str(r.min_leg_length) +
                                     ") and robot.max_leg_length (" + str(r.max_leg_length) + "), not " +
                                     str(r.leg_length));
  if (r.max_force_factor < 1.0)
    fail(at, "robot.max_force_factor", "must be at least 1 (the feet must carry the weight), not " +
                                           str(r.max_force_factor));
  const Gait& g = s.gait;
  check_positive(at, "sample_time", s.sample_time);
  check_non_negative(at, "gait.single_support", g.single_support);
  check_non_negative(at, "gait.double_support", g.double_support);
  if (g.steps < 1)
    fail(at, "gait.steps", "the contact schedule has no support: at least one footstep is needed, not " +
                               std::to_string(g.steps));
  if (g.single_support < s.sample_time - 1e-9)
    fail(at, "gait.single_support", "the contact schedule has no sampled support: the single support (" +
                                        str(g.single_support) + " s) is shorter than one sample (" +
                                        str(s.sample_time) + " s)");
  if (s.plant_substeps < 1)
    fail(at, "plant_substeps", "must be at least 1, not " + std::to_string(s.plant_substeps));
  check_non_negative(at, "gait.stand", g.stand);
  if (std::abs(g.stand / s.sample_time - std::round(g.stand / s.sample_time)) > 1e-9 * std::max(1.0, g.stand / s.sample_time))
    fail(at, "gait.stand", "must be a whole number of samples of " + str(s.sample_time) + " s, not " + str(g.stand));
  // Sizes before anything is allocated (walking/limits.hpp).
  if (const double rows = (g.steps * (g.single_support / s.sample_time) + g.stand / s.sample_time) * s.plant_substeps;
      rows > walking::kMaxRunSamples)
    fail(at, g.stand > 0 ? "gait.stand" : "gait.steps",
         std::to_string(g.steps) + " footsteps of " + str(g.single_support / s.sample_time) + " samples" +
             (g.stand > 0 ? " and " + str(g.stand / s.sample_time) + " standing samples" : std::string()) + " × " +
             std::to_string(s.plant_substeps) + " plant_substeps make " + str(rows) +
                               " trajectory rows, more than stride's limit of " + str(walking::kMaxRunSamples));
  if (std::abs(s.samples_per_step() * s.sample_time - g.single_support) > 1e-9)
    fail(at, "gait.single_support", "must be a whole number of samples of " + str(s.sample_time) + " s, not " +
                                        str(g.single_support));
  yaml::check_pendulum_time_constant(at, {"robot.leg_length", r.leg_length, Robot{}.leg_length},
                                     {"robot.gravity", r.gravity, Robot{}.gravity},
                                     {"sample_time", s.sample_time, Scenario3d{}.sample_time});
  yaml::check_finite(at, "gait.step_length", g.step_length);
  check_non_negative(at, "gait.step_width", g.step_width);
  if (s.horizon < 1) fail(at, "horizon", "must be at least 1, not " + std::to_string(s.horizon));
  if (s.horizon > walking::kMaxHorizonSamples)
    fail(at, "horizon", std::to_string(s.horizon) + " stages is more than stride's limit of " +
                            std::to_string(walking::kMaxHorizonSamples) + " (walking/limits.hpp)");
  check_non_negative(at, "robot.leg_mass", r.leg_mass);
  if (!(2.0 * r.leg_mass < r.mass))
    fail(at, "robot.leg_mass", "two leg particles of " + str(r.leg_mass) + " kg leave no mass for the waist (robot.mass " +
                                   str(r.mass) + " kg)");
  check_non_negative(at, "robot.leg_particle_height", r.leg_particle_height);
  check_non_negative(at, "robot.swing_height", r.swing_height);
  check_non_negative(at, "weights.leg_length", s.weights.leg_length);
  check_non_negative(at, "weights.force_rate", s.weights.force_rate);
  check_non_negative(at, "weights.terminal", s.weights.terminal);
  check_non_negative(at, "weights.slip", s.weights.slip);
  check_positive(at, "slip.stiffness", s.slip.stiffness);
  if (s.solver.iterations < 0)
    fail(at, "solver.iterations", "must not be negative, not " + std::to_string(s.solver.iterations));
  if (s.solver.max_iterations < 0)
    fail(at, "solver.max_iterations", "must not be negative, not " + std::to_string(s.solver.max_iterations));
  if (s.solver.solver == solvers::MpcSolver::Rti && s.solver.iterations == 0)
    fail(at, "solver.iterations", "rti needs at least 1 iteration per sample");
  if (s.solver.integrator != "erk" && s.solver.integrator != "cvodes")
    fail(at, "solver.integrator", "expected erk or cvodes, got '" + s.solver.integrator + "'");
  if (s.solver.erk_substeps < 1 || s.solver.erk_substeps > kMaxErkSubsteps)
    fail(at, "solver.erk_substeps", "must be between 1 and " + std::to_string(kMaxErkSubsteps) + " (each is traced into "
                                    "the stage's expression graph), not " + std::to_string(s.solver.erk_substeps));
  // Ipopt options as Ipopt would take them (before: found at the first sample's solve). Checked
  // whatever the solver, since `stride run --solver ipopt` may pick it.
  if (const std::string why = solvers::IpoptSolver::check_options(s.solver.ipopt, s.solver.integrator != "cvodes");
      !why.empty())
    fail(at, "solver.ipopt", why);
  for (std::size_t i = 0; i < s.step_heights.size(); ++i)
    yaml::check_finite(at, "step_heights[" + std::to_string(i) + "]", s.step_heights[i]);
  for (int i = 0; i < 3; ++i) {
    yaml::check_finite(at, "initial.com[" + std::to_string(i) + "]", s.initial_com(i));
    yaml::check_finite(at, "initial.velocity[" + std::to_string(i) + "]", s.initial_velocity(i));
  }
  // Every footstep within the leg's reach of the CoM standing over the one before.
  for (int i = 0; i + 1 < g.steps; ++i) {
    const double reach = (s.footstep(i + 1) - com_between(s.footstep(i), s.footstep(i + 1), r.leg_length)).norm();
    if (reach < r.min_leg_length || reach > r.max_leg_length) {
      const std::size_t listed = std::min<std::size_t>(static_cast<std::size_t>(i) + 1, s.step_heights.size() - 1);
      const std::string key = s.step_heights.empty() ? "gait" : "step_heights[" + std::to_string(listed) + "]";
      fail(at, key, "footstep " + std::to_string(i + 1) + " (surface at " + str(s.footstep(i + 1).z()) +
                        " m) is out of the leg's reach: " + str(reach) + " m from the CoM between footsteps " +
                        std::to_string(i) + " and " + std::to_string(i + 1) + " (at l0 from footstep " +
                        std::to_string(i) + ", surface " + str(s.footstep(i).z()) + " m), outside [" +
                        str(r.min_leg_length) + ", " + str(r.max_leg_length) + "] m (robot.min_leg_length, "
                        "robot.max_leg_length)");
    }
  }
  const double initial_leg = (s.initial_com - s.footstep(0)).norm();
  if (initial_leg > r.max_leg_length || s.initial_com.z() <= s.footstep(0).z())
    fail(at, "initial.com", "the CoM must stand above footstep 0 within the leg's reach (" + str(r.max_leg_length) +
                                " m), not " + str(initial_leg) + " m from it");
}

// Ipopt options NAME: VALUE (int, real or text by the YAML scalar).
void read_ipopt(Reader& r, const YAML::Node& node, const std::string& key, solvers::IpoptOptions& options) {
  if (node.IsNull()) return;
  if (!node.IsMap()) r.fail(key, "expected a map of Ipopt options NAME: VALUE, got " + yaml::describe(node));
  for (auto entry = node.begin(); entry != node.end(); ++entry) {
    const YAML::Node name = entry->first, value = entry->second;
    const std::string path = key + "." + (name.IsScalar() ? name.Scalar() : std::string("?"));
    if (!name.IsScalar() || !value.IsScalar()) r.fail(path, "expected NAME: VALUE with a plain value");
    if (value.Tag() == "?") {
      int i = 0;
      double d = 0.0;
      if (YAML::convert<int>::decode(value, i)) {
        options.set(name.Scalar(), i);
        continue;
      }
      if (YAML::convert<double>::decode(value, d)) {
        options.set(name.Scalar(), r.number(value, path));
        continue;
      }
    }
    options.set(name.Scalar(), value.Scalar());
  }
}

Eigen::Vector3d read_vector(Reader& r, const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence() || node.size() != 3)
    r.fail(key, "expected [x, y, z], got " +
                    (node.IsSequence() ? std::to_string(node.size()) + " numbers" : yaml::describe(node)));
  return {r.number(node[0], key + "[0]"), r.number(node[1], key + "[1]"), r.number(node[2], key + "[2]")};
}

void read_scenario(Reader& r, const YAML::Node& root, Scenario3d& s) {
  Robot& robot = s.robot;
  Gait& gait = s.gait;
  r.map(root, "",
        {{"name", [&](const YAML::Node& v, const std::string& k) { s.name = r.text(v, k); }},
         {"model",
          [&](const YAML::Node& v, const std::string& k) {
            constexpr ContactModel models[] = {ContactModel::VerticalForces, ContactModel::ForceEdges,
                                               ContactModel::Accelerations, ContactModel::MultiParticle};
            s.model = models[r.choice(
                v, k, {"point_mass_3d", "contact_force_edges", "point_mass_acceleration_3d", "multi_particle"})];
          }},
         {"robot",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"mass", r.into(robot.mass)},
                   {"gravity", r.into(robot.gravity)},
                   {"leg_length", r.into(robot.leg_length)},
                   {"foot_length", r.into(robot.foot_length)},
                   {"foot_width", r.into(robot.foot_width)},
                   {"max_force_factor", r.into(robot.max_force_factor)},
                   {"friction", r.into(robot.friction)},
                   {"min_leg_length", r.into(robot.min_leg_length)},
                   {"max_leg_length", r.into(robot.max_leg_length)},
                   {"leg_mass", r.into(robot.leg_mass)},
                   {"leg_particle_height", r.into(robot.leg_particle_height)},
                   {"swing_height", r.into(robot.swing_height)}});
          }},
         {"gait",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"single_support", r.into(gait.single_support)},
                   {"double_support", r.into(gait.double_support)},
                   {"step_length", r.into(gait.step_length)},
                   {"step_width", r.into(gait.step_width)},
                   {"steps", r.into(gait.steps)},
                   {"stand", r.into(gait.stand)},
                   {"first_support",
                    [&](const YAML::Node& n, const std::string& kk) {
                      gait.first_support_left = r.choice(n, kk, {"left", "right"}) == 0;
                    }}});
          }},
         {"step_heights",
          [&](const YAML::Node& v, const std::string& k) {
            s.step_heights.clear();
            r.list(v, k, [&](const YAML::Node& item, const std::string& item_key) {
              s.step_heights.push_back(r.number(item, item_key));
            });
          }},
         {"sample_time", r.into(s.sample_time)},
         {"horizon", r.into(s.horizon)},
         {"weights",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"leg_length", r.into(s.weights.leg_length)},
                   {"force_rate", r.into(s.weights.force_rate)},
                   {"terminal", r.into(s.weights.terminal)},
                   {"slip", r.into(s.weights.slip)}});
          }},
         {"slip",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"stiffness", r.into(s.slip.stiffness)},
                   {"target", [&](const YAML::Node& n, const std::string& kk) {
                      s.slip.target = r.choice(n, kk, {"as_printed", "gravity_compensated"}) == 0
                                          ? models::SlipTarget::AsPrinted
                                          : models::SlipTarget::GravityCompensated;
                    }}});
          }},
         {"solver",
          [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"name",
                    [&](const YAML::Node& n, const std::string& kk) {
                      constexpr solvers::MpcSolver solvers[] = {solvers::MpcSolver::Ipopt, solvers::MpcSolver::Sqp,
                                                                solvers::MpcSolver::Rti};
                      s.solver.solver = solvers[r.choice(n, kk, {"ipopt", "sqp", "rti"})];
                    }},
                   {"iterations", r.into(s.solver.iterations)},
                   {"max_iterations", r.into(s.solver.max_iterations)},
                   {"integrator", [&](const YAML::Node& n, const std::string& kk) {
                      s.solver.integrator = r.choice(n, kk, {"erk", "cvodes"}) == 0 ? "erk" : "cvodes";
                    }},
                   {"erk_substeps", r.into(s.solver.erk_substeps)},
                   {"ipopt", [&](const YAML::Node& n, const std::string& kk) { read_ipopt(r, n, kk, s.solver.ipopt); }}});
          }},
         {"plant_substeps", r.into(s.plant_substeps)},
         {"initial", [&](const YAML::Node& v, const std::string& k) {
            r.map(v, k,
                  {{"com", [&](const YAML::Node& n, const std::string& kk) { s.initial_com = read_vector(r, n, kk); }},
                   {"velocity",
                    [&](const YAML::Node& n, const std::string& kk) { s.initial_velocity = read_vector(r, n, kk); }}});
          }}});
}

}  // namespace

// The default initial state: Scenario3d::initial_com's comment.
void fill_defaults(Scenario3d& s) {
  if (std::isnan(s.initial_com.x())) {
    const Eigen::Vector3d first = s.footstep(0);
    Eigen::Vector3d before = s.footstep(1);  // footstep −1 mirrored: same side as footstep 1
    before.x() = first.x() - s.gait.step_length;
    before.z() = first.z();
    s.initial_com = com_between(first, before, s.robot.leg_length);
  }
  if (std::isnan(s.initial_velocity.x())) {
    // The symmetric LIPM orbit over footstep 0 (ω² = g / l0, CoP at the foot centre): sagittal
    // x(t) ∝ sinh(ω(t − S/2)), lateral y(t) ∝ cosh(ω(t − S/2)) relative to the foot.
    const double omega = std::sqrt(s.robot.gravity / s.robot.leg_length);
    const double half = 0.5 * omega * s.gait.single_support;
    const Eigen::Vector2d offset = s.footstep(0).head<2>() - s.initial_com.head<2>();
    s.initial_velocity = {half > 0 ? offset.x() * omega / std::tanh(half) : 0.0, offset.y() * omega * std::tanh(half), 0.0};
  }
}

bool is_3d_scenario(const std::filesystem::path& file) {
  const YAML::Node root = yaml::load_document(file);
  return root.IsMap() && root["model"].IsDefined();
}

Scenario3d load_scenario3d(const std::filesystem::path& file) {
  const YAML::Node root = yaml::load_document(file);
  Scenario3d s;
  s.source = file;
  s.name = file.stem().string();
  KeyLocations at(file);
  at.record("", root.Mark());
  Reader reader(at);
  if (!root.IsMap())
    reader.fail("", "expected a map of sections (name, model, robot, gait, step_heights, sample_time, horizon, "
                    "weights, slip, solver, plant_substeps, initial), got " + yaml::describe(root));
  try {
    read_scenario(reader, root, s);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks node types first
    throw ScenarioError(file.string() + ": " + e.what());
  }
  yaml::check_plain_name(at, s.name);
  fill_defaults(s);
  check_values(s, at);
  return s;
}

void validate(const Scenario3d& scenario) {
  check_values(scenario, KeyLocations{});
}

}  // namespace stride::walking3d
