#pragma once
// Trajectories on disk: TUM ("t tx ty tz qx qy qz qw", t in seconds), KITTI (12 numbers of a
// row-major 3x4 [R|t] per line, paired by index) and EuRoC ground truth
// (state_groundtruth_estimate0/data.csv). Each pose is that of a body frame B in a reference
// frame R (for mimic's runs: the interface I in the world W).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/time.h"

namespace mimic::core {

struct StampedPose {
  Timestamp_ns t_ns = 0;
  Eigen::Vector3d p_RB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_RB = Eigen::Quaterniond::Identity();
};

using Trajectory = std::vector<StampedPose>;

// One row of EuRoC's ground truth: pose, velocity and the IMU biases.
struct EurocGroundTruthSample {
  StampedPose pose;
  Eigen::Vector3d v_RB_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
};

// Readers throw core::Error naming the file and line on a missing file, a short or
// non-numeric row, a non-finite value or timestamps that go backwards. Lines starting with
// '#' and blank lines are skipped. Quaternions are normalized on reading.
Trajectory ReadTumTrajectory(const std::string& path);
// KITTI files carry no time: pose i gets t = i * period_ns.
Trajectory ReadKittiTrajectory(const std::string& path, Timestamp_ns period_ns = 1);
std::vector<EurocGroundTruthSample> ReadEurocGroundTruth(const std::string& path);
// The poses of EuRoC ground truth alone.
Trajectory PosesOf(const std::vector<EurocGroundTruthSample>& samples);

// The pose at t_ns, interpolated between the two samples around it (linear in position,
// slerp in orientation); nullopt outside [front, back] or for an empty trajectory.
// `poses` must be sorted by time.
std::optional<StampedPose> InterpolatePose(const Trajectory& poses, Timestamp_ns t_ns);

// Writes TUM with full precision, through a temporary file renamed into place, so a failed
// write never leaves a half-written trajectory. Throws core::Error naming the file.
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);

}  // namespace mimic::core
