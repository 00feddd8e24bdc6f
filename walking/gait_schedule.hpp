#pragma once
// The gait's finite-state machine (§2.5.3, figure 2.9) on the sample grid: which foot supports
// the CoP at each previewed sample, and what happens to the support-foot state f at each
// stage (the step displacement Δf_k of models/lipm_walking.hpp).
//
// A support covers P = (single + double support) / T samples: its first sample is the instant
// the previous double support ends (the other foot lifts off), its last the touchdown of the
// foot in the air (the start of the next double support). T equals the double support, so no
// sample falls strictly inside one (§2.5.1): every sample is constrained to a single foot —
// except while standing (D), when the CoP may use the rectangle spanned by both aligned soles.
//
// Start: standing in D, the first single support begins `start_delay_samples` later; the QPs
// before it already preview it (DESIGN.md: from a centred CoM nothing else is viable).
// Stop (reference zero): the foot in the air lands freely, `steps_before_stop` more steps land
// freely (the thesis' sl, figure 2.9: 0 by default), the next step lands aligned with the
// support foot, then D (figure 2.9, right). A reference that becomes non-zero again cancels a
// stop whose last step has not landed yet; from D, walking restarts `start_delay_samples` later.
#include <cstdint>
#include <span>

namespace stride::walking {

enum class Support : std::int8_t { Double, Left, Right };
const char* to_string(Support support);  // "DS", "L", "R"
inline Support other(Support s) {
  return s == Support::Left ? Support::Right : Support::Left;
}

/// What Δf_k does at stage k (between previewed samples k and k + 1).
enum class Transition : std::int8_t {
  None,          // same support: Δf_k = 0
  StartWalking,  // D → the first support foot: Δf_k = that foot − the feet's midpoint (known)
  Landing,       // the foot in the air (or the next one to lift) lands: Δf_k free (2.62)
  Landed,        // the foot in the air has just touched down: Δf_k = its position − f_k (known)
  StopWalking,   // the last support → D: Δf_k = the midpoint of the aligned feet − f_k (known)
};

struct PreviewStage {
  Support next_support = Support::Double;  // the support of sample k + 1
  Transition transition = Transition::None;
  bool foot_in_air = false;  // Landing of the foot now in the air: (2.25) applies
  bool aligned_landing_after =
      false;  // the support of k + 1 is the last: its swing foot lands aligned
};

class GaitSchedule {
 public:
  /// P samples per support (≥ 2), the first support foot, the start delay in samples (≥ 1),
  /// the free steps a stop makes before its aligned one (≥ 0, the thesis' sl).
  GaitSchedule(int samples_per_support, Support first_support, int start_delay_samples,
               int steps_before_stop = 0);

  Support current_support() const { return support_; }
  bool standing() const { return support_ == Support::Double; }
  /// Index of the current sample within its support, 0..P−1 (walking only).
  int sample_in_support() const { return sample_in_support_; }
  int samples_per_support() const { return samples_per_support_; }
  /// Walking and the foot in the air lands aligned (this support is the last).
  bool last_support() const { return last_support_; }
  /// Walking and this support began from standing (the first step of a walk).
  bool first_support() const { return first_support_; }
  /// Samples until the foot in the air touches down (walking: P − 1 − sample_in_support()).
  int samples_to_touchdown() const { return samples_per_support_ - 1 - sample_in_support_; }

  /// The next N stages, given whether the velocity reference is zero now (it is held over the
  /// horizon). out.size() = N.
  void preview(bool reference_is_zero, std::span<PreviewStage> out) const;

  /// Moves to the next sample; `reference_is_zero` is the reference at that sample.
  void advance(bool reference_is_zero);

 private:
  // Whether a support that begins now with the reference `reference_is_zero` is the last,
  // counting down `free_steps_left` (the free supports a stop still makes).
  bool begins_last_support(bool reference_is_zero, int& free_steps_left) const;

  int samples_per_support_;
  int start_delay_;
  int steps_before_stop_;
  int free_steps_left_;  // of a stop under way: free supports before the last
  Support support_ = Support::Double;
  int sample_in_support_ = 0;
  int start_in_ = 0;  // standing: samples until the first support (0: not scheduled)
  bool last_support_ = false;
  bool first_support_ = false;
  Support next_first_support_;  // standing: the foot the next start puts the CoP on
};

}  // namespace stride::walking
