#pragma once
// A Mahony AHRS (explicit complementary filter with an integral term) on the inertial unit:
// the orientation sensor's stand-in for datasets without orient0/. It turns imu0's gyro and
// accelerometer into q^OS at the inertial rate.
//
// Frames (docs/design.md, "Frames and conventions"):
// - S: the inertial sensor frame, in which w_S_radps and f_S_mps2 are measured.
// - O: the AHRS's own gravity-aligned reference, fixed when the filter initializes:
//     z_O points up, opposite to gravity (an accelerometer at rest measures f ≈ +g·z_O,
//       i.e. R_OS · f_S ≈ (0, 0, +g)),
//     x_O is the horizontal projection of S's x axis at initialization (yaw = 0 at start);
//       where S's x axis is within kAhrsHeadingFallbackAngle_rad of the vertical, its
//       projection has no usable direction, and then y_O is the horizontal projection of S's
//       y axis instead (S's y axis is then nearly horizontal),
//     y_O = z_O × x_O (right-handed).
//   O's yaw is therefore only as good as the gyro: it drifts with the unobservable part of the
//   gyro bias (the component along gravity); tilt (roll and pitch) does not drift.
// - The output q_OS rotates S-vectors into O: x_O = R(q_OS) · x_S.
//   O is z-up while mimic's world W is y-up; the bootstrap's R^WO (docs/design.md) absorbs that,
//   together with the unknown yaw of O.
//
// Units: seconds and radians in the math, int64 nanoseconds on timestamps.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/config.h"
#include "core/samples.h"
#include "core/time.h"

namespace mimic::core {

// Below this angle between S's x axis and the vertical, the heading of O is taken from S's y
// axis (see above): the projection of x would be short and its direction noise-dominated.
inline constexpr double kAhrsHeadingFallbackAngle_rad = 10.0 * EIGEN_PI / 180.0;

struct AhrsOptions {
  // The tilt error obeys (linearized) ë + kp·ė + ki·e = 0 on top of the gyro's errors:
  // natural frequency sqrt(ki), damping kp / (2·sqrt(ki)).
  //
  // Proportional gain on the tilt error [1/s]: the bandwidth with which the accelerometer's
  // "up" pulls the gyro-integrated attitude; 1/kp is the time constant of the tilt
  // correction. The accelerometer is a poor "up" under motion (a multirotor's or a walker's
  // horizontal accelerations barely change |f|, so the gating below misses them), and with
  // the bias seeded at rest the gyro holds the tilt well for tens of seconds, so the default
  // is slow (10 s). The defaults were chosen on EuRoC V1_02_medium against its ground truth
  // (max tilt error about 1.8°; a 0.5 s⁻¹ gain gives about 3°).
  double kp_per_s = 0.1;
  // Integral gain on the tilt error [1/s^2]: how fast the gyro bias estimate follows the
  // accumulated tilt error. Only the bias components perpendicular to gravity are observable.
  // Default: natural period about 50 s, damping about 0.4.
  double ki_per_s2 = 0.015;
  // Magnitude of gravity [m/s^2].
  double gravity_mps2 = 9.81;
  // Accelerometer gating [fraction of gravity_mps2]: the accelerometer corrects the tilt only
  // when ||f_S| − g| <= accel_trust_fraction · g, since under linear acceleration f_S is no
  // longer the "up" direction. Also the rest test for the initialization window.
  double accel_trust_fraction = 0.05;
  // Initialization window [s]: the accelerometer (and gyro) samples over this duration are
  // averaged to set the initial tilt (and gyro bias). 0 initializes on the first sample. The
  // window restarts while its mean specific force fails the accelerometer gating.
  double init_duration_s = 0.2;
  // Seed the gyro bias with the mean gyro over the initialization window when the sensor
  // rests there (the vertical bias component, unobservable afterwards, is then known too).
  bool init_gyro_bias_at_rest = true;
  // Rest test for that seeding [rad/s]: the RMS distance of the window's gyro samples from
  // their mean rate (the spread a turn or a shake produces; rotor vibration at rest, as in
  // EuRoC's first seconds, stays below it).
  double init_rest_max_gyro_rms_radps = 0.05;
  // Bound on the gyro bias estimate's norm [rad/s] (anti-windup of the integral term).
  double max_gyro_bias_radps = 0.2;
  // Largest accepted gap between consecutive samples [s]; a longer one is an error, since
  // integrating one rate reading over it would be a guess.
  double max_dt_s = 0.1;
};

// Reads each field of AhrsOptions from `node` (keys as the field names), defaulting to the
// values above, and validates each against its range. Throws core::Error naming the key.
AhrsOptions LoadAhrsOptions(const ConfigNode& node);

class MahonyAhrs {
 public:
  // Throws core::Error when an option is out of its range (as LoadAhrsOptions checks).
  explicit MahonyAhrs(const AhrsOptions& options);

  // Consumes one inertial sample and returns the attitude q_OS at its time.
  // Until initialized(), the output is the tilt of the window's mean specific force with
  // yaw 0 (no gyro integration): usable for display, not as a measurement.
  // Throws core::Error (and leaves the filter unchanged) when the sample holds a non-finite
  // value, when its timestamp does not increase, or when the gap exceeds max_dt_s.
  OrientationSample Update(const InertialSample& sample);

  // True once the initialization window has completed.
  bool initialized() const { return initialized_; }
  // The current gyro bias estimate b_S [rad/s] (subtracted from w_S_radps).
  const Eigen::Vector3d& gyro_bias_estimate() const { return gyro_bias_S_radps_; }
  // The last output attitude.
  const Eigen::Quaterniond& q_OS() const { return q_OS_; }
  // Whether the last Update (after initialization) used the accelerometer correction.
  bool accel_used() const { return accel_used_; }
  const AhrsOptions& options() const { return options_; }

 private:
  void Validate(const InertialSample& sample) const;
  OrientationSample Initialize(const InertialSample& sample);
  OrientationSample Propagate(const InertialSample& sample);
  bool AccelTrusted(double f_norm_mps2) const;

  AhrsOptions options_;
  bool has_previous_ = false;
  Timestamp_ns previous_t_ns_ = 0;
  Eigen::Vector3d previous_w_S_radps_ = Eigen::Vector3d::Zero();

  bool initialized_ = false;
  Timestamp_ns init_start_t_ns_ = 0;
  std::vector<InertialSample> init_window_;

  Eigen::Quaterniond q_OS_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_S_radps_ = Eigen::Vector3d::Zero();
  bool accel_used_ = false;
};

// The tilt-only attitude whose "up" is the direction of f_S_mps2 (R_OS · f_S ∥ +z_O), with
// yaw fixed by the heading convention above. f_S_mps2 must be finite and nonzero (checked).
Eigen::Quaterniond TiltFromSpecificForce(const Eigen::Vector3d& f_S_mps2);

// Stream adapter: runs a fresh MahonyAhrs over `samples` and returns q_OS for every sample
// from the one that completes initialization on (earlier samples produce no output, as a real
// orientation sensor reports nothing until it has aligned). Throws as Update does.
std::vector<OrientationSample> RunAhrs(const std::vector<InertialSample>& samples,
                                       const AhrsOptions& options);

}  // namespace mimic::core
