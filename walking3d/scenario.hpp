#pragma once
// A 3D walking experiment of thesis chapter 4 (§4.3): the point mass walks over predefined
// footsteps — possibly on stairs — controlled by a nonlinear MPC on its contact forces. Read from
// a YAML file in scenarios/ (format: scenarios/README.md, "3D scenarios"); every field defaults
// to §4.3.1, so a file states what differs. The file's `model:` key tells a 3D scenario from a
// chapter-2 one.
//
// Time: the 100 ms double supports are not sampled (§4.3.1): the MPC's clock runs through the
// single supports only, footstep i spanning [i, i + 1) · single_support, and the support foot
// switches instantly at the boundaries.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <stride/models/slip.hpp>
#include <stride/solvers/ipopt/ipopt_solver.hpp>
#include <stride/solvers/mpc_controller.hpp>
#include <stride/walking/scenario_error.hpp>

namespace stride::walking3d {

using walking::ScenarioError;

/// How the contact forces are parameterised.
enum class ContactModel {
  VerticalForces,  // models/point_mass_3d.hpp: one vertical force per foot corner, (4.27)–(4.32)
  ForceEdges,      // models/contact_force_edges.hpp: friction-pyramid edges (4.9)–(4.11)
  Accelerations,   // models/point_mass_acceleration_3d.hpp: c̈ controls, feasibility (4.46)–(4.49)
  MultiParticle,   // models/contact_force_edges.hpp MultiParticle: waist and two leg particles, §4.2.1
};

/// "point_mass_3d", "contact_force_edges", "point_mass_acceleration_3d", "multi_particle".
std::string_view model_name(ContactModel model);

struct Robot {
  double mass = 50.0;          // m [kg]
  double gravity = 9.81;       // g [m/s²], positive magnitude
  double leg_length = 1.0;     // l0 [m], nominal
  double foot_length = 0.20;   // [m], along x
  double foot_width = 0.10;    // [m], along y
  double max_force_factor = 2.0;  // a corner's normal force ≤ this · m g (4.41); not Accelerations
  double friction = 0.5;       // μ of the pyramids (ForceEdges, Accelerations)
  // What the leg can reach: a footstep whose surface lies nearer than min_leg_length or farther
  // than max_leg_length from the CoM standing over the previous one is rejected (and in the run,
  // a CoM farther than max_leg_length from its support foot has fallen).
  double min_leg_length = 0.7;  // [m]
  double max_leg_length = 1.1;  // [m]
  // MultiParticle: each leg particle's mass, its height above its foot, and how high the swing
  // foot rises above the line between its footsteps (walking3d/leg_particles.hpp).
  double leg_mass = 7.5;               // [kg], HRP-2's legs: 30 % of the mass together (§3.6.2)
  double leg_particle_height = 0.4;    // [m]
  double swing_height = 0.05;          // [m]
};

struct Gait {
  double single_support = 0.7;  // [s], sampled
  double double_support = 0.1;  // [s], not sampled (only reported)
  double step_length = 0.2;     // [m], forward distance of consecutive footsteps
  double step_width = 0.2;      // [m], lateral distance of the feet
  int steps = 10;               // footsteps walked; the run lasts steps · single_support + stand
  double stand = 0.0;           // [s] standing on the last footstep after the walk
  bool first_support_left = true;  // footstep 0 is the left foot (y = +step_width / 2)
};

struct Weights {
  // (4.35). stride's costs are ½ Σ w r²; (4.38) writes the leg-length term without the ½ that
  // the others have, so its weight as printed is 2.
  double leg_length = 2.0;
  double force_rate = 1e-8;   // α (4.36)
  double terminal = 1e3;      // γ (4.37)
  double slip = 0.0;          // β (4.43); 0: no compliance term
};

struct SolverSettings {
  solvers::MpcSolver solver = solvers::MpcSolver::Rti;
  int iterations = 2;             // SQP iterations per sample (§4.3.2: 2); sqp: 0 = to convergence
  int max_iterations = 0;         // sqp to convergence, ipopt: the iteration limit (0: the solver's)
  std::string integrator = "erk";  // erk (RK4) or cvodes
  int erk_substeps = 2;            // RK4 steps per sample
  solvers::IpoptOptions ipopt;     // extra Ipopt options (solver: ipopt)
};

struct Scenario3d {
  std::string name;
  std::filesystem::path source;
  ContactModel model = ContactModel::VerticalForces;
  Robot robot;
  Gait gait;
  // Surface height under footstep i (stairs); footsteps beyond the list keep its last value.
  std::vector<double> step_heights;
  double sample_time = 0.1;  // T [s]
  int horizon = 10;          // N
  Weights weights;
  models::SlipTerm slip;     // stiffness and target of (4.43); its weight is weights.slip
  SolverSettings solver;
  int plant_substeps = 10;   // RK4 steps of the plant per sample, one trajectory.csv row each
  // Initial CoM position and velocity (world frame). Default: between the footstep before the
  // first (mirrored) and the first, at the height where the leg to the first has length l0,
  // with the velocity of the symmetric LIPM orbit over the first footstep (ω² = g / l0).
  Eigen::Vector3d initial_com = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d initial_velocity = Eigen::Vector3d::Constant(std::nan(""));

  int samples_per_step() const;
  int standing_samples() const;
  int total_samples() const { return gait.steps * samples_per_step() + standing_samples(); }
  /// Centre of footstep i (its surface height in z), for any i ≥ 0: the pattern continues past
  /// the walked steps (support_of_sample clamps, so the horizon stands on the last one).
  Eigen::Vector3d footstep(int i) const;
  /// The footstep supporting sample j (clamped to the last one).
  int support_of_sample(int j) const;
};

/// Whether `file` is a 3D scenario (has a top-level `model:` key). Throws ScenarioError if it
/// cannot be read or parsed.
bool is_3d_scenario(const std::filesystem::path& file);

/// Reads and checks a 3D scenario file; throws ScenarioError naming the file, line and key.
Scenario3d load_scenario3d(const std::filesystem::path& file);

/// Fills what the file may leave open (the initial state) from the rest.
void fill_defaults(Scenario3d& scenario);

/// Checks the values (also of a scenario built in code, after fill_defaults); throws
/// ScenarioError naming the key.
void validate(const Scenario3d& scenario);

}  // namespace stride::walking3d
