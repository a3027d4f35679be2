#pragma once
// R̂^WO for replaying a recorded run: the run folder does not keep the filter's alignment of
// the orientation sensor's reference O to W, so it is recomputed from the run itself. Each
// orientation reading q^OS(t) with the run's q^WI(t) (interpolated at the reading's time)
// gives one alignment q^WO = q^WI ⊗ q^IS ⊗ q^OS* (AlignSensorReference); their mean
// (core/rotation_mean.h, the filter's own over its alignment window) averages out the filter's
// per-frame orientation error. The smoother still estimates a correction δθ.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/samples.h"
#include "core/trajectory.h"

namespace mimic::tools::refine {

struct SensorAlignment {
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();
  int readings = 0;  // orientation readings inside the trajectory's time span
};

// nullopt when no reading lies inside [trajectory.front().t_ns, trajectory.back().t_ns].
std::optional<SensorAlignment> MeanSensorAlignment(
    const core::Trajectory& trajectory_WI, const std::vector<core::OrientationSample>& readings,
    const Eigen::Quaterniond& q_IS);

}  // namespace mimic::tools::refine
