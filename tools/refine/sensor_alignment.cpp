#include "tools/refine/sensor_alignment.h"

#include "backend/orientation_measurement.h"
#include "core/rotation_mean.h"

namespace mimic::tools::refine {

std::optional<SensorAlignment> MeanSensorAlignment(
    const core::Trajectory& trajectory_WI, const std::vector<core::OrientationSample>& readings,
    const Eigen::Quaterniond& q_IS) {
  core::RotationMean mean;
  for (const core::OrientationSample& reading : readings) {
    const std::optional<core::StampedPose> T_WI = core::InterpolatePose(trajectory_WI, reading.t_ns);
    if (!T_WI) continue;
    mean.Add(backend::AlignSensorReference(T_WI->q_RB, q_IS, reading.q_OS));
  }
  if (mean.empty()) return std::nullopt;
  SensorAlignment out;
  out.q_WO = mean.Mean();
  out.readings = mean.count();
  return out;
}

}  // namespace mimic::tools::refine
