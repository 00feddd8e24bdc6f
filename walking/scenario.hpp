#pragma once
// A closed-loop walking experiment (issue 5, thesis chapter 2): robot dimensions, gait timing,
// MPC horizon and weights, piecewise-constant velocity references, pushes and duration, as read
// from a YAML file in scenarios/ (format documented in scenarios/README.md). Every field has the
// default of the thesis' §2.3 scenario (HRP-2-like robot), so a file only states what differs.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <stride/walking/scenario_error.hpp>

namespace stride::walking {

struct Robot {
  double com_height = 0.814;    // h [m], constant (the LIPM plane)
  double gravity = 9.81;        // g [m/s²], positive magnitude (DESIGN.md: z = c − (h/g) c̈)
  double sole_length = 0.2172;  // along the foot's x axis [m]
  double sole_width = 0.138;    // along the foot's y axis [m]
  double cop_margin = 0.03;     // the CoP stays this far inside the sole's edges [m] (2.57)
  double feet_distance = 0.2;   // lateral distance of the foot centres at rest [m]
  // Feasible landing positions of the right foot's centre relative to the left support foot,
  // in the support foot's frame, a convex polygon listed counter-clockwise (2.62), figure 2.10;
  // mirrored (y → −y) for the left foot relative to the right one.
  std::vector<Eigen::Vector2d> foot_polygon = {
      {-0.28, -0.2}, {-0.2, -0.3}, {0.0, -0.4}, {0.2, -0.3}, {0.28, -0.2}};
  double max_foot_speed = 1.0;  // v_max of (2.25): Cartesian speed of the foot in the air [m/s]
  // Orientation limits (2.31)–(2.33): trunk relative to the support foot, and the feet
  // relative to each other (self-collision).
  double max_trunk_foot_yaw = 0.5;         // Δθ_max [rad]
  double max_trunk_foot_yaw_rate = 2.0;    // Δθ̇_max [rad/s]
  double max_trunk_foot_yaw_accel = 10.0;  // Δθ̈_max [rad/s²]
  double max_feet_yaw = 0.35;              // |θ_left − θ_right| [rad]
};

struct Gait {
  double single_support = 0.7;  // [s]
  double double_support = 0.1;  // [s]; one sample long in the thesis (T = double_support)
  // Which foot leaves the ground first. The right one: the left foot supports steps 1, 3, …,
  // so that herdt2010's push to the left at 2.4 s (the start of step 3) meets a planted left
  // foot (with the left foot first, the left foot has just lifted off, the CoM moves right, and
  // a 0.2 m/s push carries the capture point beyond the polygon's reach: scenarios/README.md).
  bool first_step_right = true;
  // Standing double support before the first step [s] — the QPs meanwhile preview the first
  // single support — and, after a stop, from a non-zero reference to the next first step.
  double start_delay = 0.8;
  // Free steps a stop makes after the foot in the air lands and before the aligned step (the
  // thesis' sl, figure 2.9).
  int steps_before_stop = 0;
};

struct Horizon {
  double sample_time = 0.1;  // T [s]
  int samples = 16;          // N
};

/// Weights of objective (2.47); a weight of 0 switches its term off.
struct Weights {
  double velocity = 1.0;       // instantaneous velocity tracking (2.26)
  double jerk = 1e-6;          // α (2.27)
  double cop_centring = 1e-6;  // β (2.28)
  double mean_velocity = 0.0;  // γ: two-step mean velocity (2.29)
};

/// The velocity reference from `start` [s] until the next segment's start (or the end).
struct ReferenceSegment {
  double start = 0.0;
  double vx = 0.0, vy = 0.0;  // [m/s], in the trunk frame
  double wz = 0.0;            // yaw rate [rad/s]
  /// No motion asked for: the gait stops (§2.5.3).
  bool is_zero() const { return vx == 0.0 && vy == 0.0 && wz == 0.0; }
};

/// An instantaneous change of the CoM velocity at time `time` [s] (world frame).
struct Push {
  double time = 0.0;
  double dvx = 0.0, dvy = 0.0;  // [m/s]
};

/// How the controller treats the CoP (§2.3.3 compares the two).
enum class CopMode {
  Free,         // CoP anywhere in the shrunk sole: (2.26)–(2.29) with constraints (2.57)
  FootCentres,  // baseline: the CoP tracks the foot centres (β large), as preview control does
};

struct ControllerOptions {
  CopMode cop_mode = CopMode::Free;
  double baseline_cop_weight = 1e3;  // β of the FootCentres baseline (≫ the velocity weight)
  bool warm_start = true;            // the previous sample's working set, shifted (§2.5.2)
  // Before the walk, build each gait phase's QP structures and solver (WalkingMpc::prepare), so
  // that no sample pays for a phase's first use; the trajectory is the same up to rounding.
  bool prepare_phases = true;
  // ℓ1 penalty of softened constraints when a sample is infeasible (0: hard constraints; the
  // previous plan, shifted, is applied instead and the sample counted as infeasible).
  double soft_constraint_penalty = 1e4;
  int max_qp_iterations = 1000;
  // A preview that ends standing keeps its last capture point c + ċ/ω this far inside the CoP
  // region (2.57) [m]: the robot comes to rest there, with this much room left for the CoP to
  // correct (not in the thesis; walking/walking_mpc.cpp).
  double capture_margin = 0.01;
};

// A predefined CoM height (§3.1, (3.22)): quintics between the redirection instants around each
// double support, c^z(t_r) = robot.com_height, ċ^z(t_r) = ∓redirection_speed (down into the
// double support, up out of it), c̈^z(t_r) = 0; at rest while standing, into the first step and
// out of the last (walking/vertical_motion.hpp). The MPC is then linear time-varying.
struct VerticalMotion {
  bool enabled = false;            // a `vertical:` section is given
  double redirection_speed = 0.0;  // |ċ^z(t_r)| [m/s]
};

// Appendix C's three-point-mass model (§3.6.2–3.6.4): the CoP constraints (3.50) on the CoP of
// a waist particle (the state's CoM) and two leg particles that follow the feet's quintics
// (3.34), (3.39)–(3.49) (walking/walking_mpc.hpp). Absent: chapter 2's one point mass. Only the
// masses' ratios matter; the defaults are those identified on the shipped biped (`stride biped
// identify`, the legs' mean).
struct ThreeMassSection {
  bool enabled = false;     // a `three_mass:` section is given
  double waist_mass = 52.8;  // [kg]
  double leg_mass = 2.6;     // [kg], each leg
  double leg_height = 0.361;  // of a leg particle above its foot's sole centre [m]
};

/// How the MPC keeps the legs' geometry feasible (§3.2–3.3; the three schemes of §3.4).
enum class FeasibilityScheme {
  FootPolygon,        // chapter 2: the landing polygon (2.62) of robot.foot_polygon
  ComPolyhedron,      // (3.8)–(3.9): the CoM within reach of both feet at the double supports'
                      // ends (robot/reachable_set.hpp); of (2.62) only the edges facing the
                      // support foot stay (self-collision)
  ComPolyhedronToes,  // the same with (3.17) at the double supports' ends: the rear foot turns
                      // about its toe as its CoP passes the toe joint (3.12)
};
const char* to_string(FeasibilityScheme scheme);  // "foot_polygon", "com_polyhedron", "com_polyhedron_toes"

struct Reachability {
  FeasibilityScheme constraints = FeasibilityScheme::FootPolygon;
  // The CoM polygons (robot/reachable_set.hpp); empty: the shipped biped's. A relative path in a
  // scenario file is relative to that file's folder.
  std::filesystem::path reachable_set;
  bool uses_toes() const { return constraints == FeasibilityScheme::ComPolyhedronToes; }
  /// reachable_set, or the shipped biped's file if it is empty.
  std::filesystem::path reachable_set_file() const;
};

struct Scenario {
  std::string name;              // the file's stem unless `name:` is given
  std::filesystem::path source;  // the file it was read from (empty if built in code)
  Robot robot;
  Gait gait;
  Horizon horizon;
  Weights weights;
  ControllerOptions controller;
  VerticalMotion vertical;
  ThreeMassSection three_mass;
  Reachability reachability;
  std::vector<ReferenceSegment> references = {ReferenceSegment{}};  // sorted, first start 0
  std::vector<Push> pushes;                                         // sorted by time
  double duration = 20.0;                                           // [s]
  // Non-fatal findings of the loader (e.g. a reference beyond what the foot polygon allows),
  // each "FILE:LINE:COLUMN: KEY: message".
  std::vector<std::string> warnings;

  /// The reference segment in force at time t.
  const ReferenceSegment& reference_at(double t) const;
};

/// Reads and checks a scenario file; throws ScenarioError naming the file, line and key.
Scenario load_scenario(const std::filesystem::path& file);

/// A value put into a scenario file's YAML before it is read: `key` a path as the errors spell
/// it ("robot.com_height", "references[1].vx"), `value` YAML text ("0.85", "com_polyhedron").
struct ScenarioOverride {
  std::string key, value;
};

/// The same with the overrides applied in order (maps are created where keys are missing; a
/// list index must exist); throws ScenarioError naming the override that cannot be applied.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<ScenarioOverride>& overrides);

/// The scenario file's YAML with the overrides put in, as text (yaml-cpp drops the comments).
/// Throws ScenarioError as load_scenario does for a file or override it cannot read.
std::string scenario_yaml(const std::filesystem::path& file, const std::vector<ScenarioOverride>& overrides);

/// Checks a scenario's values (also those built in code); throws ScenarioError naming the key.
void validate(const Scenario& scenario);

}  // namespace stride::walking
