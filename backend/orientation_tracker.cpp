#include "backend/orientation_tracker.h"

#include "core/rotation.h"
#include "core/time.h"

namespace mimic::backend {

void OrientationTracker::AddReading(const core::OrientationSample& reading) {
  has_reading_ = true;
  q_OS_ = reading.q_OS;
  t_ns_ = reading.t_ns;
}

void OrientationTracker::AddRate(core::Timestamp_ns t_ns, const Eigen::Vector3d& w_S_radps) {
  w_S_radps_ = w_S_radps;
  if (!has_reading_ || t_ns <= t_ns_) return;
  const double dt_s = core::NanosecondsToSeconds(t_ns - t_ns_);
  q_OS_ = (q_OS_ * core::QuatFromRotationVector(w_S_radps * dt_s)).normalized();
  t_ns_ = t_ns;
}

Eigen::Quaterniond OrientationTracker::At(core::Timestamp_ns t_ns) const {
  const double dt_s = core::NanosecondsToSeconds(t_ns - t_ns_);
  return (q_OS_ * core::QuatFromRotationVector(w_S_radps_ * dt_s)).normalized();
}

}  // namespace mimic::backend
