#pragma once
// R^OS between orientation readings: the latest reading carried forward by the gyro. The
// accelerometer (200 Hz) outpaces the orientation sensor (30 Hz), and a 33 ms old R^OS turns
// gravity by ω·33 ms (0.3 rad at the paper's 9 rad/s shake), so the filter and the smoother
// both turn each specific force into W with this instead of the last reading.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/samples.h"

namespace mimic::backend {

class OrientationTracker {
 public:
  // Restarts from the reading.
  void AddReading(const core::OrientationSample& reading);
  // Carries R^OS forward to t_ns with ω^S held over the interval since the last update (ω^S
  // is in S, so it composes on the right). Ignored before the first reading or for an older t.
  void AddRate(core::Timestamp_ns t_ns, const Eigen::Vector3d& w_S_radps);

  bool has_reading() const { return has_reading_; }
  const Eigen::Quaterniond& q_OS() const { return q_OS_; }
  core::Timestamp_ns t_ns() const { return t_ns_; }
  // R^OS at t_ns, extrapolated from the last update with the last rate (t_ns may be earlier).
  Eigen::Quaterniond At(core::Timestamp_ns t_ns) const;

 private:
  bool has_reading_ = false;
  Eigen::Quaterniond q_OS_ = Eigen::Quaterniond::Identity();
  core::Timestamp_ns t_ns_ = 0;
  Eigen::Vector3d w_S_radps_ = Eigen::Vector3d::Zero();
};

}  // namespace mimic::backend
