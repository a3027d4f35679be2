#include "tools/simulate/sensor_options.h"

#include <cmath>

#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

// Table I: the orientation sensor updates at up to 180 Hz.
constexpr double kMaxOrientationRate_hz = 180.0;
constexpr double kMaxImuRate_hz = 10000.0;
constexpr double kMaxGroundTruthRate_hz = 10000.0;
// Ground truth must resolve the motion that the camera and the IMU see.
constexpr double kMinGroundTruthRate_hz = 200.0;
constexpr double kMinRate_hz = 1.0;
constexpr double kMaxAngle_deg = 180.0;
constexpr int kQuaternionSize = 4;
constexpr double kUnitNormTolerance = 1e-6;

OrientationSensorOptions LoadOrientation(const ConfigNode& node) {
  OrientationSensorOptions o;
  o.rate_hz = node.GetDouble("rate_hz", o.rate_hz, Range::Between(kMinRate_hz, kMaxOrientationRate_hz));
  o.yaw_offset_O_rad = GetDegreesAsRadians(node, "yaw_offset_O_deg", 0.0,
                                           Range::Between(-kMaxAngle_deg, kMaxAngle_deg));
  o.pitch_roll_noise_rad = GetDegreesAsRadians(node, "pitch_roll_noise_deg",
                                               o.pitch_roll_noise_rad / kRadiansPerDegree,
                                               Range::Between(0.0, kMaxAngle_deg));
  o.yaw_noise_rad = GetDegreesAsRadians(node, "yaw_noise_deg", o.yaw_noise_rad / kRadiansPerDegree,
                                        Range::Between(0.0, kMaxAngle_deg));
  o.resolution_rad = GetDegreesAsRadians(node, "resolution_deg", o.resolution_rad / kRadiansPerDegree,
                                         Range::Between(0.0, kMaxAngle_deg));
  return o;
}

ImuOptions LoadImu(const ConfigNode& node) {
  ImuOptions m;
  m.rate_hz = node.GetDouble("rate_hz", m.rate_hz, Range::Between(kMinRate_hz, kMaxImuRate_hz));
  m.gyroscope_noise_density = node.GetDouble("gyroscope_noise_density", m.gyroscope_noise_density, Range::AtLeast(0.0));
  m.gyroscope_random_walk = node.GetDouble("gyroscope_random_walk", m.gyroscope_random_walk, Range::AtLeast(0.0));
  m.accelerometer_noise_density = node.GetDouble("accelerometer_noise_density", m.accelerometer_noise_density,
                                                 Range::AtLeast(0.0));
  m.accelerometer_random_walk = node.GetDouble("accelerometer_random_walk", m.accelerometer_random_walk,
                                               Range::AtLeast(0.0));
  m.initial_gyro_bias_S_radps = GetVector3(node, "initial_gyro_bias_radps", m.initial_gyro_bias_S_radps);
  m.initial_accel_bias_S_mps2 = GetVector3(node, "initial_accel_bias_mps2", m.initial_accel_bias_S_mps2);
  return m;
}

}  // namespace

InertialUnitOptions LoadInertialUnitOptions(const ConfigNode& node) {
  InertialUnitOptions u;
  if (node.Has("q_IS_wxyz")) {
    const Eigen::VectorXd q = node.RequireVector("q_IS_wxyz", kQuaternionSize);
    if (std::abs(q.norm() - 1.0) > kUnitNormTolerance) node.Fail("q_IS_wxyz", "must be a unit quaternion");
    u.q_IS = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  if (node.Has("orientation")) u.orientation = LoadOrientation(node.Section("orientation"));
  if (node.Has("imu")) u.imu = LoadImu(node.Section("imu"));
  return u;
}

GroundTruthOptions LoadGroundTruthOptions(const ConfigNode& node) {
  GroundTruthOptions g;
  g.rate_hz = node.GetDouble("rate_hz", g.rate_hz, Range::Between(kMinGroundTruthRate_hz, kMaxGroundTruthRate_hz));
  return g;
}

}  // namespace mimic::tools::simulate
