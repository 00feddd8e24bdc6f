#pragma once
// The leg particles' share of the three-mass CoP (3.34) over the walking MPC's preview
// (appendix C, §3.6.4). Per previewed sample i = k + 1, relative to its support foot f:
//   z − f = (1 − λ)(z_w − f) + σ + Σ κ Δf_j,     λ = 1 − m_w (c̈_w^z + g) / Σ_k m_k (c̈_k^z + g),
// the stance leg's particle resting above f (γ relative to f is 0) and the swing leg's moving
// with its foot: from rest where it lifted off, f − Δf_p, to rest where it lands, f + Δf_n,
// along the quintic of (3.39)–(3.48), c − f = S Δf_n + (S − 1) Δf_p, c̈ = S̈ (Δf_n + Δf_p) with
// S(s) = 10 s³ − 15 s⁴ + 6 s⁵ of the swing's phase s, Δf_p and Δf_n the steps that began and end
// the support (3.49). The swing in the air now follows instead the replanned quintic from its
// measured state to the landing, S then of the time left. Its height is the swing's profile
// (walking/swing_foot.hpp), each particle `leg_height` above its foot. A step the gait fixes
// (Landed, StartWalking, StopWalking: the feet's start and end stance are twice the support
// shift from the midpoint) goes into σ; a free one (Landing) becomes a coupling κ on that
// stage's Δf. A landing beyond the horizon is taken to mirror the previous step about the support
// foot's axis, Δf_n ≈ R diag(1, −1) Rᵀ Δf_p (the feet alternate), R the support's yaw. Standing
// (D), both legs rest symmetrically about f and only λ remains.
#include <array>
#include <span>

#include <Eigen/Core>

#include <stride/walking/gait_schedule.hpp>
#include <stride/walking/scenario.hpp>

namespace stride::walking {

struct StepCoupling {
  int stage = -1;  // the stage whose step Δf it reads; −1: none
  Eigen::Matrix2d coefficient = Eigen::Matrix2d::Zero();  // z − f gains coefficient · Δf (world frame)
};

struct LegCopTerms {
  double leg_share = 0.0;                                  // λ
  Eigen::Vector2d constant = Eigen::Vector2d::Zero();      // σ, world frame [m]
  std::array<StepCoupling, 2> steps{};                     // κ of the free steps
};

/// The preview and what is measured of the foot in the air now.
struct LegPreviewInput {
  std::span<const PreviewStage> preview;
  std::span<const Eigen::Vector2d> steps;  // Δf_k the gait fixes (read where step_free is 0)
  std::span<const char> step_free;         // whether Δf_k is a variable of the QP
  std::span<const double> support_yaw;     // the yaw of sample k + 1's support [rad]
  Support current = Support::Double;
  int sample_in_support = 0, samples_per_support = 2;
  double sample_time = 0.1, gravity = 9.81;
  // The foot in the air now relative to the support foot f_0 (walking only): position,
  // velocity, acceleration, and where it lifted off.
  Eigen::Vector2d swing_position = Eigen::Vector2d::Zero(), swing_velocity = Eigen::Vector2d::Zero(),
                  swing_acceleration = Eigen::Vector2d::Zero(), lift_off = Eigen::Vector2d::Zero();
  // The waist's c̈^z at samples 1..N, and now.
  std::span<const double> waist_height_acceleration;
  double waist_height_acceleration_now = 0.0;
};

/// Fills out[k] for the samples k + 1, k = 0..N−1 (out.size() = N = preview.size()), and `now`
/// for sample 0 (all measured: no coupling).
void preview_leg_cop_terms(const ThreeMassSection& masses, const LegPreviewInput& in, std::span<LegCopTerms> out,
                           LegCopTerms& now);

}  // namespace stride::walking
