#include "backend/frame_result.h"

namespace mimic::backend {

const char* ToString(FeatureTrackStatus status) {
  switch (status) {
    case FeatureTrackStatus::kMeasured: return "measured";
    case FeatureTrackStatus::kFailed: return "failed";
    case FeatureTrackStatus::kNotTried: return "not-tried";
    case FeatureTrackStatus::kInitializing: return "initializing";
  }
  return "?";
}

}  // namespace mimic::backend
