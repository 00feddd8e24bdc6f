#include <stride/walking/gait_schedule.hpp>

#include <stdexcept>
#include <string>

namespace stride::walking {

const char* to_string(Support support) {
  switch (support) {
    case Support::Double:
      return "DS";
    case Support::Left:
      return "L";
    case Support::Right:
      return "R";
  }
  return "?";
}

GaitSchedule::GaitSchedule(int samples_per_support, Support first_support, int start_delay_samples,
                           int steps_before_stop)
    : samples_per_support_(samples_per_support),
      start_delay_(start_delay_samples),
      steps_before_stop_(steps_before_stop),
      free_steps_left_(steps_before_stop),
      start_in_(start_delay_samples),
      next_first_support_(first_support) {
  if (samples_per_support < 2)
    throw std::invalid_argument("GaitSchedule: a support needs at least 2 samples, got " +
                                std::to_string(samples_per_support));
  if (start_delay_samples < 1)
    throw std::invalid_argument("GaitSchedule: the start delay needs at least 1 sample, got " +
                                std::to_string(start_delay_samples));
  if (first_support == Support::Double)
    throw std::invalid_argument("GaitSchedule: the first support must be a foot");
  if (steps_before_stop < 0)
    throw std::invalid_argument("GaitSchedule: steps before a stop must be >= 0, got " +
                                std::to_string(steps_before_stop));
}

bool GaitSchedule::begins_last_support(bool reference_is_zero, int& free_steps_left) const {
  if (!reference_is_zero) {
    free_steps_left = steps_before_stop_;
    return false;
  }
  if (free_steps_left > 0) {
    --free_steps_left;
    return false;
  }
  return true;
}

void GaitSchedule::preview(bool reference_is_zero, std::span<PreviewStage> out) const {
  const int n = static_cast<int>(out.size());
  const int P = samples_per_support_;
  Support support = support_;
  int stage = 0;
  const auto emit = [&](Support next, Transition t, bool in_air, bool aligned_after) {
    if (stage < n) out[static_cast<std::size_t>(stage)] = {next, t, in_air, aligned_after};
    ++stage;
  };
  // Walking supports from `support` on, the first one ending after `remaining` more stages
  // (its transition at stage `remaining`), the first Landing being the foot in the air if
  // `in_air`. A stop plan (reference zero) ends after the support that lands aligned.
  int free_steps_left = free_steps_left_;
  const auto walk = [&](int remaining, bool in_air, bool this_is_last) {
    bool last = this_is_last;
    bool first_landing = true;
    while (stage < n) {
      for (int i = 0; i < remaining && stage < n; ++i) emit(support, Transition::None, false, last);
      if (stage >= n) break;
      if (last) {
        emit(Support::Double, Transition::StopWalking, false, false);
        while (stage < n) emit(Support::Double, Transition::None, false, false);
        break;
      }
      const bool landed = first_landing && in_air && remaining == 0;
      // Whether the next support lands its swing foot aligned.
      const bool next_last = begins_last_support(reference_is_zero, free_steps_left);
      support = other(support);
      emit(support, landed ? Transition::Landed : Transition::Landing,
           first_landing && in_air && !landed, next_last);
      first_landing = false;
      last = next_last;
      remaining = P - 1;
    }
  };

  if (support_ == Support::Double) {
    if (start_in_ == 0) {
      while (stage < n) emit(Support::Double, Transition::None, false, false);
      return;
    }
    for (int i = 0; i < start_in_ - 1 && stage < n; ++i)
      emit(Support::Double, Transition::None, false, false);
    if (stage >= n) return;
    support = next_first_support_;
    const bool first_is_last = begins_last_support(reference_is_zero, free_steps_left);
    emit(support, Transition::StartWalking, false, first_is_last);
    walk(P - 1, false, first_is_last);
    return;
  }
  walk(P - 1 - sample_in_support_, true, last_support_ && reference_is_zero);
}

void GaitSchedule::advance(bool reference_is_zero) {
  const int P = samples_per_support_;
  if (support_ == Support::Double) {
    if (start_in_ == 0) {
      if (!reference_is_zero) start_in_ = start_delay_;  // restart after a stop
      return;
    }
    if (--start_in_ == 0) {
      support_ = next_first_support_;
      sample_in_support_ = 0;
      first_support_ = true;
      last_support_ = begins_last_support(reference_is_zero, free_steps_left_);
    }
    return;
  }
  // A stop is cancelled while the aligned step has not landed.
  if (!reference_is_zero) free_steps_left_ = steps_before_stop_;
  if (last_support_ && !reference_is_zero && sample_in_support_ < P - 1) last_support_ = false;
  if (++sample_in_support_ < P) return;
  if (last_support_) {  // the aligned foot landed: stand, restart with the foot that did not stop
    next_first_support_ = support_;  // the support foot of the stop carries on; the other lifts
    support_ = Support::Double;
    first_support_ = false;
    start_in_ = reference_is_zero ? 0 : start_delay_;
    last_support_ = false;
    return;
  }
  support_ = other(support_);
  sample_in_support_ = 0;
  first_support_ = false;
  last_support_ = begins_last_support(reference_is_zero, free_steps_left_);
}

}  // namespace stride::walking
