// Per-feature match statistics and MonoSLAM's deletion rule (10 attempts, 50 % success).

#include <gtest/gtest.h>

#include "frontend/match_stats.h"

namespace mimic::frontend {
namespace {

// The map manager's numbers (backend MapManagementOptions defaults, configs/paper.yaml).
constexpr int kMinAttempts = 10;
constexpr double kMinSuccessRatio = 0.5;

TEST(FeatureMatchStats, CountsAttemptsSuccessesAndFailureRuns) {
  FeatureMatchStats s;
  EXPECT_DOUBLE_EQ(s.success_ratio(), 1.0);
  for (MatchStatus m : {MatchStatus::kMatched, MatchStatus::kFailed, MatchStatus::kFailed,
                        MatchStatus::kNotTried, MatchStatus::kFailed}) {
    s.Record(m);
  }
  EXPECT_EQ(s.attempts, 4);
  EXPECT_EQ(s.successes, 1);
  EXPECT_EQ(s.consecutive_failures, 3);  // not tried does not break the run
  EXPECT_EQ(s.not_tried, 1);
  EXPECT_DOUBLE_EQ(s.success_ratio(), 0.25);
  s.Record(MatchStatus::kMatched);
  EXPECT_EQ(s.consecutive_failures, 0);
  EXPECT_EQ(s.successes, 2);
}

FeatureMatchStats Stats(int attempts, int successes) {
  FeatureMatchStats s;
  for (int i = 0; i < attempts; ++i) s.Record(i < successes ? MatchStatus::kMatched : MatchStatus::kFailed);
  return s;
}

TEST(ShouldDeleteFeature, OnlyAfterEnoughAttemptsAndBelowTheRatio) {
  EXPECT_FALSE(ShouldDeleteFeature(Stats(9, 0), kMinAttempts, kMinSuccessRatio));   // too early
  EXPECT_TRUE(ShouldDeleteFeature(Stats(10, 4), kMinAttempts, kMinSuccessRatio));
  EXPECT_FALSE(ShouldDeleteFeature(Stats(10, 5), kMinAttempts, kMinSuccessRatio));  // exactly 50 %
  EXPECT_TRUE(ShouldDeleteFeature(Stats(30, 14), kMinAttempts, kMinSuccessRatio));
  FeatureMatchStats never_tried;
  for (int i = 0; i < 50; ++i) never_tried.Record(MatchStatus::kNotTried);
  EXPECT_FALSE(ShouldDeleteFeature(never_tried, kMinAttempts, kMinSuccessRatio));
}

}  // namespace
}  // namespace mimic::frontend
