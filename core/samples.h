#pragma once
// The sensor samples that flow from the sources into the estimator, each stamped in ns.
// Frames: S is the inertial/orientation sensor frame, O the orientation sensor's own
// gravity-aligned reference frame (see docs/design.md, "Frames and conventions").

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <variant>

#include "core/time.h"

namespace mimic::core {

// One grey image from the interface camera.
struct CameraFrame {
  Timestamp_ns t_ns = 0;
  cv::Mat image;        // CV_8UC1
  std::string source;   // file it came from, for error messages; empty for live frames
};

// One reading of the orientation sensor: the attitude of S in O.
struct OrientationSample {
  Timestamp_ns t_ns = 0;
  Eigen::Quaterniond q_OS = Eigen::Quaterniond::Identity();
};

// One reading of the inertial unit in S: angular rate and specific force (gravity included,
// as an accelerometer measures it: +9.81 m/s^2 upward at rest).
struct InertialSample {
  Timestamp_ns t_ns = 0;
  Eigen::Vector3d w_S_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_S_mps2 = Eigen::Vector3d::Zero();
};

using SensorSample = std::variant<CameraFrame, OrientationSample, InertialSample>;

// The timestamp of whichever sample the variant holds.
Timestamp_ns TimestampOf(const SensorSample& sample);

}  // namespace mimic::core
