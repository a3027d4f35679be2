#pragma once
// The accelerometer and gyro of the inertial unit (imu0): specific force and angular rate in
// S, with white noise and a random-walk bias each.
//
// Model, per sample k at t_k (rate r, dt = 1/r), S at I's origin with R_WS = R_WI R_IS:
//   w_S = R_SW w_W + b_g + n_g,           n_g ~ N(0, (gyroscope_noise_density^2 r) I)
//   f_S = R_SW (a_W - g_W) + b_a + n_a,   n_a ~ N(0, (accelerometer_noise_density^2 r) I)
//   b(k+1) = b(k) + random_walk sqrt(dt) N(0, I), starting from the configured biases,
// the discrete forms of EuRoC's continuous-time densities (Kalibr's IMU noise model).

#include <Eigen/Core>
#include <vector>

#include "core/samples.h"
#include "core/sensor_calibration.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/random.h"
#include "tools/simulate/sensor_options.h"

namespace mimic::tools::simulate {

// The biases in S at one IMU sample.
struct ImuBias {
  core::Timestamp_ns t_ns = 0;
  Eigen::Vector3d gyro_S_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_S_mps2 = Eigen::Vector3d::Zero();
};

struct InertialSimulation {
  std::vector<core::InertialSample> samples;
  std::vector<ImuBias> biases;  // the bias each sample carries, same times
};

// The noise-free reading at t: what the sensor would measure with no noise and no bias.
core::InertialSample IdealInertialSample(const MotionModel& motion, const Eigen::Quaterniond& q_IS,
                                         double gravity_mps2, core::Timestamp_ns t_ns);

// Every sample from t = 0 to duration_s at the IMU's rate.
InertialSimulation SimulateInertialSensor(const MotionModel& motion, const InertialUnitOptions& unit,
                                          double gravity_mps2, double duration_s, Rng* rng);

// The bias at t, linearly interpolated between the samples (held beyond the ends).
ImuBias BiasAt(const std::vector<ImuBias>& biases, core::Timestamp_ns t_ns);

// What imu0/sensor.yaml records: T_BS = (R_IS, 0) in the body I, the rate and the noise. Given
// the nominal unit, not MountedInertialUnit's, so that a mounting fault stays unrecorded.
core::InertialCalibration InertialCalibrationOf(const InertialUnitOptions& unit);

}  // namespace mimic::tools::simulate
