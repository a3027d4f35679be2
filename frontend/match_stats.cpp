#include "frontend/match_stats.h"

namespace mimic::frontend {

void FeatureMatchStats::Record(MatchStatus status) {
  switch (status) {
    case MatchStatus::kMatched:
      ++attempts;
      ++successes;
      consecutive_failures = 0;
      return;
    case MatchStatus::kFailed:
      ++attempts;
      ++consecutive_failures;
      return;
    case MatchStatus::kNotTried:
      ++not_tried;
      return;
  }
}

double FeatureMatchStats::success_ratio() const {
  if (attempts == 0) return 1.0;
  return static_cast<double>(successes) / static_cast<double>(attempts);
}

bool ShouldDeleteFeature(const FeatureMatchStats& stats, int min_attempts_before_deletion,
                         double min_success_ratio) {
  return stats.attempts >= min_attempts_before_deletion && stats.success_ratio() < min_success_ratio;
}

}  // namespace mimic::frontend
