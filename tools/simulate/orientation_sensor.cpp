#include "tools/simulate/orientation_sensor.h"

#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "tools/simulate/sample_times.h"

namespace mimic::tools::simulate {

namespace {

Eigen::Quaterniond AxisAngle(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}

double RoundTo(double angle, double step) { return step > 0.0 ? step * std::round(angle / step) : angle; }

}  // namespace

Eigen::Quaterniond OrientationReference_WO(const OrientationSensorOptions& options) {
  return AxisAngle(options.yaw_offset_O_rad, Eigen::Vector3d::UnitY());
}

Eigen::Quaterniond TrueOrientation_OS(const MotionModel& motion, const InertialUnitOptions& unit,
                                      double t_s) {
  const Eigen::Quaterniond q_WI(motion.StateAt(t_s).R_WI);
  return (OrientationReference_WO(unit.orientation).conjugate() * q_WI * unit.q_IS).normalized();
}

Eigen::Quaterniond QuantizeOrientation(const Eigen::Quaterniond& q, double resolution_rad) {
  if (resolution_rad <= 0.0) return q;
  // R = R_y(a) R_x(b) R_z(c) has R(1,2) = -sin b, R(0,2) / R(2,2) = tan a, R(1,0) / R(1,1) = tan c.
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double b = std::asin(std::clamp(-R(1, 2), -1.0, 1.0));
  const double a = std::atan2(R(0, 2), R(2, 2));
  const double c = std::atan2(R(1, 0), R(1, 1));
  return (AxisAngle(RoundTo(a, resolution_rad), Eigen::Vector3d::UnitY()) *
          AxisAngle(RoundTo(b, resolution_rad), Eigen::Vector3d::UnitX()) *
          AxisAngle(RoundTo(c, resolution_rad), Eigen::Vector3d::UnitZ()))
      .normalized();
}

Eigen::Quaterniond MeasureOrientation(const Eigen::Quaterniond& q_OS_true,
                                      const OrientationSensorOptions& options, Rng* rng) {
  // Draw order fixed (x, y, z) so the stream is reproducible.
  const double tilt_x = rng->Normal(options.pitch_roll_noise_rad);
  const double heading = rng->Normal(options.yaw_noise_rad);
  const double tilt_z = rng->Normal(options.pitch_roll_noise_rad);
  const Eigen::Quaterniond error_O = core::QuatFromRotationVector(Eigen::Vector3d(tilt_x, heading, tilt_z));
  return QuantizeOrientation((error_O * q_OS_true).normalized(), options.resolution_rad);
}

std::vector<core::OrientationSample> SimulateOrientationSensor(const MotionModel& motion,
                                                               const InertialUnitOptions& unit,
                                                               double duration_s, Rng* rng) {
  std::vector<core::OrientationSample> samples;
  for (const core::Timestamp_ns t_ns : SampleTimes_ns(unit.orientation.rate_hz, duration_s)) {
    core::OrientationSample s;
    s.t_ns = t_ns;
    s.q_OS = MeasureOrientation(TrueOrientation_OS(motion, unit, core::NanosecondsToSeconds(t_ns)),
                                unit.orientation, rng);
    samples.push_back(s);
  }
  return samples;
}

core::OrientationCalibration OrientationCalibrationOf(const InertialUnitOptions& unit) {
  core::OrientationCalibration c;
  c.T_BS = Eigen::Isometry3d::Identity();
  c.T_BS.linear() = unit.q_IS.toRotationMatrix();
  c.rate_hz = unit.orientation.rate_hz;
  c.pitch_roll_noise_rad = unit.orientation.pitch_roll_noise_rad;
  c.yaw_noise_rad = unit.orientation.yaw_noise_rad;
  c.resolution_rad = unit.orientation.resolution_rad;
  return c;
}

}  // namespace mimic::tools::simulate
