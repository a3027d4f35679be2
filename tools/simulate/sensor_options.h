#pragma once
// The inertial unit (the paper's InertiaCube3: an orientation sensor and an accelerometer,
// plus the gyro EuRoC's imu0 carries) and the ground-truth recorder. Read from the scenario's
// `inertial_unit:` and `ground_truth:` sections; docs/simulator.md lists every key.
//
// Frames: S is the unit's frame, mounted in I by R_IS (rotation only: S sits at I's origin,
// since the filter models no lever arm); O is the orientation sensor's own reference frame,
// gravity-aligned (y up, like W) and turned about the vertical from W by yaw_offset_O, so
// R_WO = R_y(yaw_offset_O).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/config.h"

namespace mimic::tools::simulate {

// The paper's Table I: RMS accuracy 0.25 deg in pitch and roll, 1 deg in yaw; resolution
// 0.03 deg; 30 Hz (up to 180 Hz).
struct OrientationSensorOptions {
  double rate_hz = 30.0;
  double yaw_offset_O_rad = 0.0;
  double pitch_roll_noise_rad = 0.25 * M_PI / 180.0;  // about O's horizontal axes
  double yaw_noise_rad = 1.0 * M_PI / 180.0;          // about O's vertical axis
  double resolution_rad = 0.03 * M_PI / 180.0;        // the reported Euler angles' step
};

// White noise and bias random walk, in EuRoC's units (imu0/sensor.yaml keys).
struct ImuOptions {
  double rate_hz = 200.0;
  double gyroscope_noise_density = 2.0e-3;      // rad / s / sqrt(Hz)
  double gyroscope_random_walk = 1.0e-4;        // rad / s^2 / sqrt(Hz)
  double accelerometer_noise_density = 2.0e-2;  // m / s^2 / sqrt(Hz)
  double accelerometer_random_walk = 1.0e-3;    // m / s^3 / sqrt(Hz)
  Eigen::Vector3d initial_gyro_bias_S_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_accel_bias_S_mps2 = Eigen::Vector3d::Zero();
};

struct InertialUnitOptions {
  Eigen::Quaterniond q_IS = Eigen::Quaterniond::Identity();
  OrientationSensorOptions orientation;
  ImuOptions imu;
};

struct GroundTruthOptions {
  double rate_hz = 200.0;
};

InertialUnitOptions LoadInertialUnitOptions(const core::ConfigNode& node);
GroundTruthOptions LoadGroundTruthOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
