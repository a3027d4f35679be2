#include "core/sensor_calibration.h"

namespace mimic::core {

namespace {
const char* const kPoseKey = "T_BS";
constexpr int kHomogeneousSize = 4;
// Calibration files print rotations to about 1e-9; anything this far off is not a rotation.
constexpr double kOrthonormalTolerance = 1e-5;
// The bottom row of a homogeneous transform is (0, 0, 0, 1), printed exactly.
constexpr double kBottomRowTolerance = 1e-12;
}  // namespace

Eigen::Isometry3d LoadSensorPose(const ConfigNode& node) {
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  if (!node.Has(kPoseKey)) return T_BS;
  const Eigen::Matrix4d matrix = node.RequireMatrix(kPoseKey, kHomogeneousSize, kHomogeneousSize);
  const Eigen::Matrix3d R = matrix.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isIdentity(kOrthonormalTolerance)) {
    node.Fail(kPoseKey, "rotation part is not orthonormal");
  }
  if (!matrix.row(3).isApprox(Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0), kBottomRowTolerance)) {
    node.Fail(kPoseKey, "bottom row must be [0, 0, 0, 1]");
  }
  T_BS.matrix() = matrix;
  return T_BS;
}

InertialCalibration LoadInertialCalibration(const ConfigNode& node) {
  InertialCalibration calib;
  calib.T_BS = LoadSensorPose(node);
  calib.rate_hz = node.GetDouble("rate_hz", 0.0, Range::AtLeast(0.0));
  calib.gyroscope_noise_density =
      node.RequireDouble("gyroscope_noise_density", Range::AtLeast(0.0));
  calib.gyroscope_random_walk = node.RequireDouble("gyroscope_random_walk", Range::AtLeast(0.0));
  calib.accelerometer_noise_density =
      node.RequireDouble("accelerometer_noise_density", Range::AtLeast(0.0));
  calib.accelerometer_random_walk =
      node.RequireDouble("accelerometer_random_walk", Range::AtLeast(0.0));
  return calib;
}

OrientationCalibration LoadOrientationCalibration(const ConfigNode& node) {
  OrientationCalibration calib;
  calib.T_BS = LoadSensorPose(node);
  calib.rate_hz = node.GetDouble("rate_hz", 0.0, Range::AtLeast(0.0));
  calib.pitch_roll_noise_rad = node.RequireDouble("pitch_roll_noise_rad", Range::AtLeast(0.0));
  calib.yaw_noise_rad = node.RequireDouble("yaw_noise_rad", Range::AtLeast(0.0));
  calib.resolution_rad = node.RequireDouble("resolution_rad", Range::AtLeast(0.0));
  return calib;
}

}  // namespace mimic::core
