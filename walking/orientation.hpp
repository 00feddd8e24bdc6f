#pragma once
// Yaw planning for the preview horizon (thesis §2.4, §2.8.5). The orientations of the trunk and
// of the previewed support feet are fixed before the translational QP, which therefore stays
// linear (the foot yaws enter (2.15) and (2.19) through sines and cosines). Feasibility is
// verified analytically, as in §2.8.5, rather than by the small QP (2.30).
//
// The trunk yaw c^θ(t), t = 0 at sample 0, is a quartic acceleration phase from the current
// (θ_c, ω_c, α_c) to a constant target rate ω_t reached with zero acceleration, then constant
// rate until the end of the horizon (§2.8.5, first paragraph and point 1). Every previewed
// support foot is aligned with the trunk at the middle of its support period (point 6), its
// yaw change over the swing limited by the hip's yaw rate (point 7), then clamped against the
// other foot for self-collision and for a rectangular double support reachable in one swing
// (points 8, 9). ω_t is the reference rate,
// reduced until the trunk-foot limits (2.31)–(2.33) hold against every foot on the ground
// (points 2–5 and 10). Plain data in and out; no dependency on the rest of walking/.
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace stride::walking {

enum class Foot { Left, Right };

/// The orientation limits of (2.31)–(2.33) and self-collision; the defaults are those of
/// walking::Robot (max_trunk_foot_yaw, …_rate, …_accel, max_feet_yaw).
struct YawLimits {
  double trunk_foot_yaw = 0.5;         // Δθ_max [rad] (2.31)
  double trunk_foot_yaw_rate = 2.0;    // Δθ̇_max [rad/s] (2.32)
  double trunk_foot_yaw_accel = 10.0;  // Δθ̈_max [rad/s²] (2.33)
  double feet_yaw = 0.35;              // |θ_left − θ_right| [rad]
};

/// A previewed step: `foot` supports from sample `first_sample` (1..N) to `last_sample`. The
/// last step's `last_sample` may lie beyond N: its yaw is then the trunk's (extrapolated at
/// constant rate) at the middle of its whole support, which keeps re-planning consistent as the
/// horizon recedes; its limits are only checked up to sample N.
struct SupportPhase {
  int first_sample = 1;
  int last_sample = 1;
  Foot foot = Foot::Right;
};

struct OrientationInput {
  double sample_time = 0.1;  // T [s]
  int samples = 16;          // N
  // The trunk now (sample 0).
  double trunk_yaw = 0.0;               // θ_c [rad]
  double trunk_yaw_rate = 0.0;          // ω_c [rad/s]
  double trunk_yaw_acceleration = 0.0;  // α_c [rad/s²]
  double reference_yaw_rate = 0.0;      // ω_ref, constant over the horizon [rad/s]
  YawLimits limits;
  // The support foot now; it supports until the first previewed step (or the horizon's end).
  double support_foot_yaw = 0.0;  // [rad]
  Foot support_foot = Foot::Left;
  // The other foot now (in the air, or on the ground in double support) [rad]; unset: the
  // first step's swing is not checked against the hip rate (point 7).
  std::optional<double> other_foot_yaw;
  // The previewed steps in time order, not overlapping (usually alternating feet, with one
  // sample of double support in between: last_sample + 1 == next first_sample).
  std::vector<SupportPhase> steps;
  // Duration of the acceleration phase started from rest in acceleration [s] (point 1's
  // "fixed period of time"); the plan reaches ω_t after it.
  double acceleration_duration = 0.4;
};

struct OrientationPlan {
  Eigen::VectorXd trunk_yaw, trunk_yaw_rate, trunk_yaw_acceleration;  // samples 0..N [N+1]
  std::vector<double> support_foot_yaw;  // per previewed step, in the order of `steps`
  double target_yaw_rate = 0.0;          // ω_t after the reductions
  double acceleration_end = 0.0;         // [s] from sample 0; ω = ω_t from then on
  // False if even the most conservative target violates a limit (e.g. the trunk was already
  // beyond Δθ_max of its support foot); the plan is then that target's, the least turning.
  bool feasible = true;
};

/// Plans the trunk and support-foot yaws; throws std::invalid_argument for a non-positive or
/// non-finite T, N < 1, non-finite states, non-positive limits, or support phases starting
/// outside 1..N, reversed or overlapping.
OrientationPlan plan_orientations(const OrientationInput& input);

}  // namespace stride::walking
