// The gait's finite-state machine (walking/gait_schedule.hpp, §2.5.3).
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include <stride/walking/gait_schedule.hpp>

namespace stride::walking {
namespace {

constexpr int kP = 8, kN = 16;

// The supports the schedule goes through over `samples` samples with reference zero-ness `zero(i)`.
template <class Zero>
std::vector<Support> realised(GaitSchedule gait, int samples, Zero zero) {
  std::vector<Support> out;
  for (int i = 1; i <= samples; ++i) {
    gait.advance(zero(i));
    out.push_back(gait.current_support());
  }
  return out;
}

TEST(GaitSchedule, StartsAfterTheDelayAndAlternatesEveryStepPeriod) {
  GaitSchedule gait(kP, Support::Left, 8);
  const std::vector<Support> s = realised(gait, 40, [](int) { return false; });
  for (int i = 1; i <= 40; ++i) {
    const Support expected = i < 8                     ? Support::Double
                             : ((i - 8) / kP) % 2 == 0 ? Support::Left
                                                       : Support::Right;
    EXPECT_EQ(s[static_cast<std::size_t>(i - 1)], expected) << "sample " << i;
  }
}

TEST(GaitSchedule, PreviewIsWhatHappensWhileTheReferenceHolds) {
  // Whatever the history, with the reference unchanged over the horizon the preview's supports
  // and transitions are those the schedule then goes through.
  for (int pattern = 0; pattern < 8; ++pattern) {
    const int steps_before_stop = pattern / 4 * 2;  // 0, then the thesis' sl = 2
    const auto zero = [&](int i) {
      switch (pattern % 4) {
        case 0:
          return false;
        case 1:
          return i >= 30;  // stop while walking
        case 2:
          return i >= 30 && i < 70;  // stop, then walk again
        default:
          return (i / 13) % 2 == 1;  // switching often, stops cancelled mid-support
      }
    };
    GaitSchedule gait(kP, Support::Right, 8, steps_before_stop);
    for (int t = 0; t < 120; ++t) {
      const bool z = zero(t);
      std::vector<PreviewStage> preview(kN);
      gait.preview(z, preview);
      GaitSchedule future = gait;
      for (int k = 0; k < kN; ++k) {
        const Support before = future.current_support();
        future.advance(z);
        const PreviewStage& s = preview[static_cast<std::size_t>(k)];
        ASSERT_EQ(s.next_support, future.current_support())
            << "pattern " << pattern << " t " << t << " k " << k;
        const bool switched = before != future.current_support() ||
                              (before != Support::Double && future.sample_in_support() == 0);
        ASSERT_EQ(s.transition != Transition::None, switched)
            << "pattern " << pattern << " t " << t << " k " << k;
        if (s.transition == Transition::StartWalking) {
          ASSERT_EQ(before, Support::Double);
        }
        if (s.transition == Transition::StopWalking) {
          ASSERT_EQ(future.current_support(), Support::Double);
        }
      }
      gait.advance(zero(t + 1));
    }
  }
}

TEST(GaitSchedule, StopsWithOneFreeLandingThenOneAlignedStep) {
  GaitSchedule gait(kP, Support::Left, 1);
  gait.advance(false);  // walking, left support, sample 0
  for (int i = 0; i < 3; ++i) gait.advance(false);
  // The reference drops to zero at sample 3 of the left support: its swing foot lands freely
  // (stage 8 − 1 − 3 = 4), the right support that follows is the last (its swing foot lands
  // aligned), then D.
  std::vector<PreviewStage> preview(kN);
  gait.preview(true, preview);
  EXPECT_EQ(preview[4].transition, Transition::Landing);
  EXPECT_TRUE(preview[4].foot_in_air);
  EXPECT_EQ(preview[4].next_support, Support::Right);
  EXPECT_TRUE(preview[4].aligned_landing_after);
  EXPECT_EQ(preview[4 + kP].transition, Transition::StopWalking);
  for (int k = 4 + kP; k < kN; ++k)
    EXPECT_EQ(preview[static_cast<std::size_t>(k)].next_support, Support::Double);
  std::vector<Support> s = realised(gait, 40, [](int) { return true; });
  EXPECT_EQ(s[3], Support::Left);
  EXPECT_EQ(s[4], Support::Right);
  EXPECT_EQ(s[4 + kP - 1], Support::Right);
  EXPECT_EQ(s[4 + kP], Support::Double);
  EXPECT_EQ(s.back(), Support::Double);  // and stays there
}

TEST(GaitSchedule, StopsAfterFreeStepsBeforeTheAlignedOne) {
  // sl = 2 (figure 2.9): as above, but two more steps land freely before the aligned one.
  GaitSchedule gait(kP, Support::Left, 1, 2);
  for (int i = 0; i < 4; ++i) gait.advance(false);
  std::vector<PreviewStage> preview(kN);
  gait.preview(true, preview);
  EXPECT_EQ(preview[4].transition, Transition::Landing);
  EXPECT_FALSE(preview[4].aligned_landing_after);
  EXPECT_EQ(preview[4 + kP].transition, Transition::Landing);  // a free step, not the stop
  std::vector<Support> s = realised(gait, 60, [](int) { return true; });
  EXPECT_EQ(s[4], Support::Right);
  EXPECT_EQ(s[4 + kP], Support::Left);
  EXPECT_EQ(s[4 + 2 * kP], Support::Right);  // the last support: its swing foot lands aligned
  EXPECT_EQ(s[4 + 3 * kP - 1], Support::Right);
  EXPECT_EQ(s[4 + 3 * kP], Support::Double);
  // A reference in between resets the count: zero from sample 4 but for sample 12, the
  // supports from samples 9 (free, one left), 17 and 25 (free, the count restarted at 12) and
  // 33 (the last) are walked, D from 41 — without the reset, D from 33.
  GaitSchedule again(kP, Support::Left, 1, 2);
  s = realised(again, 80, [](int i) { return i >= 4 && i != 12; });
  EXPECT_EQ(s[39], Support::Left);   // sample 40
  EXPECT_EQ(s[40], Support::Double);  // sample 41
}

TEST(GaitSchedule, RestartsAfterTheDelayWhenTheReferenceReturns) {
  GaitSchedule gait(kP, Support::Left, 5);
  std::vector<Support> s = realised(gait, 60, [](int i) { return i < 40; });
  // The first step starts at sample 5 whatever the reference; begun with a zero reference, it
  // is the last one (its swing foot lands aligned): D from 5 + 8 = 13. The reference returns
  // at 40: walking again 5 samples later.
  EXPECT_EQ(s[3], Support::Double);
  EXPECT_EQ(s[4], Support::Left);
  EXPECT_EQ(s[11], Support::Left);
  EXPECT_EQ(s[12], Support::Double);
  EXPECT_EQ(s[43], Support::Double);
  EXPECT_NE(s[44], Support::Double);
}

TEST(GaitSchedule, RejectsBadArguments) {
  EXPECT_THROW(GaitSchedule(1, Support::Left, 1), std::invalid_argument);
  EXPECT_THROW(GaitSchedule(8, Support::Left, 0), std::invalid_argument);
  EXPECT_THROW(GaitSchedule(8, Support::Double, 1), std::invalid_argument);
  EXPECT_THROW(GaitSchedule(8, Support::Left, 1, -1), std::invalid_argument);
}

}  // namespace
}  // namespace stride::walking
