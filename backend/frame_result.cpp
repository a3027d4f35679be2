#include "backend/frame_result.h"

namespace mimic::backend {

const char* ToString(FeatureTrackStatus status) {
  switch (status) {
    case FeatureTrackStatus::kMeasured: return "measured";
    case FeatureTrackStatus::kFailed: return "failed";
    case FeatureTrackStatus::kNotTried: return "not-tried";
    case FeatureTrackStatus::kRejected: return "rejected";
    case FeatureTrackStatus::kInitializing: return "initializing";
  }
  return "?";
}

void NisSum::Add(double update_nis, int update_dof) {
  nis += update_nis;
  dof += update_dof;
  ++updates;
}

void NisSum::Add(const NisSum& other) {
  nis += other.nis;
  dof += other.dof;
  updates += other.updates;
}

void InnovationTally::Add(const InnovationTally& other) {
  image.Add(other.image);
  orientation.Add(other.orientation);
  inertial.Add(other.inertial);
}

}  // namespace mimic::backend
