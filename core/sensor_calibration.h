#pragma once
// Calibration of the inertial unit and of the orientation sensor, as their sensor.yaml files
// hold it. imu0/sensor.yaml uses EuRoC's keys:
//   T_BS: {rows: 4, cols: 4, data: [...]}   # sensor pose in the body frame (optional: identity)
//   rate_hz: 200                            # optional, 0 = unknown
//   gyroscope_noise_density: 1.6968e-04     # rad / s / sqrt(Hz)
//   gyroscope_random_walk: 1.9393e-05       # rad / s^2 / sqrt(Hz)
//   accelerometer_noise_density: 2.0e-3     # m / s^2 / sqrt(Hz)
//   accelerometer_random_walk: 3.0e-3       # m / s^3 / sqrt(Hz)
// orient0/sensor.yaml (mimic's addition, same style; the paper's Table I for InertiaCube3):
//   T_BS, rate_hz                           # as above
//   pitch_roll_noise_rad: 0.00436           # RMS error of pitch and roll (0.25 deg)
//   yaw_noise_rad: 0.01745                  # RMS error of yaw (1 deg)
//   resolution_rad: 0.000524                # RMS angular resolution (0.03 deg)

#include <Eigen/Geometry>

#include "core/config.h"

namespace mimic::core {

struct InertialCalibration {
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  double rate_hz = 0.0;                      // 0 when unknown
  double gyroscope_noise_density = 0.0;      // rad / s / sqrt(Hz)
  double gyroscope_random_walk = 0.0;        // rad / s^2 / sqrt(Hz)
  double accelerometer_noise_density = 0.0;  // m / s^2 / sqrt(Hz)
  double accelerometer_random_walk = 0.0;    // m / s^3 / sqrt(Hz)
};

struct OrientationCalibration {
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  double rate_hz = 0.0;               // 0 when unknown
  double pitch_roll_noise_rad = 0.0;  // RMS error of pitch and roll
  double yaw_noise_rad = 0.0;         // RMS error of yaw
  double resolution_rad = 0.0;        // RMS angular resolution
};

// Read the keys above from a sensor.yaml root; throw core::Error naming file and key.
// Keys other than these (EuRoC's sensor_type, comment) are ignored.
InertialCalibration LoadInertialCalibration(const ConfigNode& node);
OrientationCalibration LoadOrientationCalibration(const ConfigNode& node);

// T_BS from `node` (identity when absent), checked to be a rigid transform.
Eigen::Isometry3d LoadSensorPose(const ConfigNode& node);

}  // namespace mimic::core
