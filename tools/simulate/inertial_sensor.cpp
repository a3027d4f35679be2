#include "tools/simulate/inertial_sensor.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "tools/simulate/sample_times.h"

namespace mimic::tools::simulate {

namespace {

Eigen::Vector3d NormalVector(Rng* rng, double sigma) {
  const double x = rng->Normal(sigma);
  const double y = rng->Normal(sigma);
  const double z = rng->Normal(sigma);
  return Eigen::Vector3d(x, y, z);
}

}  // namespace

core::InertialSample IdealInertialSample(const MotionModel& motion, const Eigen::Quaterniond& q_IS,
                                         double gravity_mps2, core::Timestamp_ns t_ns) {
  const InterfaceState state = motion.StateAt(core::NanosecondsToSeconds(t_ns));
  const Eigen::Matrix3d R_SW = (state.R_WI * q_IS.toRotationMatrix()).transpose();
  const Eigen::Vector3d g_W(0.0, -gravity_mps2, 0.0);
  core::InertialSample s;
  s.t_ns = t_ns;
  s.w_S_radps = R_SW * state.w_W_radps;
  s.f_S_mps2 = R_SW * (state.a_W_mps2 - g_W);
  return s;
}

InertialSimulation SimulateInertialSensor(const MotionModel& motion, const InertialUnitOptions& unit,
                                          double gravity_mps2, double duration_s, Rng* rng) {
  const ImuOptions& imu = unit.imu;
  const double dt_s = 1.0 / imu.rate_hz;
  const double sigma_gyro = imu.gyroscope_noise_density * std::sqrt(imu.rate_hz);
  const double sigma_accel = imu.accelerometer_noise_density * std::sqrt(imu.rate_hz);
  const double step_gyro_bias = imu.gyroscope_random_walk * std::sqrt(dt_s);
  const double step_accel_bias = imu.accelerometer_random_walk * std::sqrt(dt_s);

  InertialSimulation out;
  Eigen::Vector3d b_g = imu.initial_gyro_bias_S_radps;
  Eigen::Vector3d b_a = imu.initial_accel_bias_S_mps2;
  for (const core::Timestamp_ns t_ns : SampleTimes_ns(imu.rate_hz, duration_s)) {
    core::InertialSample s = IdealInertialSample(motion, unit.q_IS, gravity_mps2, t_ns);
    // Draw order fixed: gyro noise, accel noise, gyro bias step, accel bias step.
    s.w_S_radps += b_g + NormalVector(rng, sigma_gyro);
    s.f_S_mps2 += b_a + NormalVector(rng, sigma_accel);
    out.samples.push_back(s);
    out.biases.push_back({t_ns, b_g, b_a});
    b_g += NormalVector(rng, step_gyro_bias);
    b_a += NormalVector(rng, step_accel_bias);
  }
  return out;
}

ImuBias BiasAt(const std::vector<ImuBias>& biases, core::Timestamp_ns t_ns) {
  CHECK(!biases.empty());
  if (t_ns <= biases.front().t_ns) return {t_ns, biases.front().gyro_S_radps, biases.front().accel_S_mps2};
  if (t_ns >= biases.back().t_ns) return {t_ns, biases.back().gyro_S_radps, biases.back().accel_S_mps2};
  const auto after = std::upper_bound(biases.begin(), biases.end(), t_ns,
                                      [](core::Timestamp_ns t, const ImuBias& b) { return t < b.t_ns; });
  const ImuBias& b1 = *after;
  const ImuBias& b0 = *(after - 1);
  const double f = static_cast<double>(t_ns - b0.t_ns) / static_cast<double>(b1.t_ns - b0.t_ns);
  return {t_ns, b0.gyro_S_radps + f * (b1.gyro_S_radps - b0.gyro_S_radps),
          b0.accel_S_mps2 + f * (b1.accel_S_mps2 - b0.accel_S_mps2)};
}

core::InertialCalibration InertialCalibrationOf(const InertialUnitOptions& unit) {
  core::InertialCalibration c;
  c.T_BS = Eigen::Isometry3d::Identity();
  c.T_BS.linear() = unit.q_IS.toRotationMatrix();
  c.rate_hz = unit.imu.rate_hz;
  c.gyroscope_noise_density = unit.imu.gyroscope_noise_density;
  c.gyroscope_random_walk = unit.imu.gyroscope_random_walk;
  c.accelerometer_noise_density = unit.imu.accelerometer_noise_density;
  c.accelerometer_random_walk = unit.imu.accelerometer_random_walk;
  return c;
}

}  // namespace mimic::tools::simulate
