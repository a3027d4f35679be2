#include "core/ahrs.h"

#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/rotation.h"

// The Mahony filter (Mahony, Hamel, Pflimlin, "Nonlinear complementary filters on the special
// orthogonal group", IEEE TAC 2008), with the accelerometer as its only vector reference.
//
// The gyro drives the attitude, Ṙ_OS = R_OS [ω_S]×. Gravity gives a reference for the up
// direction in S: measured u_S = f_S/|f_S| (valid when the sensor is not accelerating), and
// predicted û_S = R_OSᵀ z_O. Under the kinematics above, dû_S/dt = û_S × ω_S, so adding the
// correction ω_S += kp·e_S with e_S = u_S × û_S gives
//   dû_S/dt = kp · û_S × (u_S × û_S) = kp · (u_S − (û_S·u_S) û_S),
// the component of u_S perpendicular to û_S: û_S turns toward u_S at rate kp·sin(error), and
// the rotation about the up axis (yaw), which e_S ⟂ û_S cannot see, is left alone.
// A constant gyro bias b leaves a steady tilt error whose correction balances it; the
// integral term b̂̇ = −ki·e_S moves that balance into the bias estimate (ω_S = w_S − b̂ + kp·e),
// so the tilt error returns to zero. Only the bias components perpendicular to gravity in S
// produce a tilt error, so only those are estimated; the vertical one is known only from the
// rest window at initialization (when seeded).

namespace mimic::core {

namespace {

struct DoubleOption {
  const char* key;
  double AhrsOptions::*member;
  Range range;
};

// The one table of option keys and ranges, used by both the loader and the constructor. The
// bounds reject nonsense and unit slips (degrees for radians, milliseconds for seconds), not
// unusual tuning.
const std::array<DoubleOption, 8>& DoubleOptions() {
  static const std::array<DoubleOption, 8> options = {{
      {"kp_per_s", &AhrsOptions::kp_per_s, Range::Between(0.0, 50.0)},
      {"ki_per_s2", &AhrsOptions::ki_per_s2, Range::Between(0.0, 10.0)},
      {"gravity_mps2", &AhrsOptions::gravity_mps2, Range::Between(9.7, 9.9)},
      {"accel_trust_fraction", &AhrsOptions::accel_trust_fraction, Range::Between(0.0, 0.9)},
      {"init_duration_s", &AhrsOptions::init_duration_s, Range::Between(0.0, 60.0)},
      {"init_rest_max_gyro_rms_radps", &AhrsOptions::init_rest_max_gyro_rms_radps,
       Range::Between(0.0, 1.0)},
      {"max_gyro_bias_radps", &AhrsOptions::max_gyro_bias_radps, Range::Between(0.0, 1.0)},
      {"max_dt_s", &AhrsOptions::max_dt_s, Range{Range::Positive().min, 10.0}},
  }};
  return options;
}
constexpr const char* kInitGyroBiasAtRestKey = "init_gyro_bias_at_rest";

// Significant digits of numbers in error messages.
constexpr int kMessageDigits = 12;

std::string Format(double x) {
  std::ostringstream out;
  out.precision(kMessageDigits);
  out << x;
  return out.str();
}

void ValidateOptions(const AhrsOptions& options) {
  for (const DoubleOption& option : DoubleOptions()) {
    const double value = options.*option.member;
    if (!(value >= option.range.min && value <= option.range.max)) {
      throw Error("AHRS option '" + std::string(option.key) + "' = " + Format(value) +
                  " is out of range [" + Format(option.range.min) + ", " +
                  Format(option.range.max) + "]");
    }
  }
}

}  // namespace

AhrsOptions LoadAhrsOptions(const ConfigNode& node) {
  AhrsOptions options;
  for (const DoubleOption& option : DoubleOptions()) {
    options.*option.member = node.GetDouble(option.key, options.*option.member, option.range);
  }
  options.init_gyro_bias_at_rest =
      node.GetBool(kInitGyroBiasAtRestKey, options.init_gyro_bias_at_rest);
  return options;
}

Eigen::Quaterniond TiltFromSpecificForce(const Eigen::Vector3d& f_S_mps2) {
  const double f_norm = f_S_mps2.norm();
  if (!std::isfinite(f_norm) || !(f_norm > 0.0)) {
    throw Error("AHRS: cannot take the tilt of a zero or non-finite specific force");
  }
  // The columns of R_SO are O's axes expressed in S; z_O is "up", along f at rest.
  const Eigen::Vector3d z_O_in_S = f_S_mps2 / f_norm;
  const auto horizontal = [&](const Eigen::Vector3d& a_S) -> Eigen::Vector3d {
    return a_S - a_S.dot(z_O_in_S) * z_O_in_S;
  };
  const Eigen::Vector3d x_S_horizontal = horizontal(Eigen::Vector3d::UnitX());
  Eigen::Vector3d x_O_in_S;
  Eigen::Vector3d y_O_in_S;
  // |horizontal(x_S)| = sin(angle between x_S and the vertical).
  if (x_S_horizontal.norm() >= std::sin(kAhrsHeadingFallbackAngle_rad)) {
    x_O_in_S = x_S_horizontal.normalized();
    y_O_in_S = z_O_in_S.cross(x_O_in_S);
  } else {
    y_O_in_S = horizontal(Eigen::Vector3d::UnitY()).normalized();
    x_O_in_S = y_O_in_S.cross(z_O_in_S);
  }
  Eigen::Matrix3d R_SO;
  R_SO.col(0) = x_O_in_S;
  R_SO.col(1) = y_O_in_S;
  R_SO.col(2) = z_O_in_S;
  return Eigen::Quaterniond(Eigen::Matrix3d(R_SO.transpose())).normalized();
}

MahonyAhrs::MahonyAhrs(const AhrsOptions& options) : options_(options) {
  ValidateOptions(options_);
}

bool MahonyAhrs::AccelTrusted(double f_norm_mps2) const {
  return f_norm_mps2 > 0.0 && std::abs(f_norm_mps2 - options_.gravity_mps2) <=
                                  options_.accel_trust_fraction * options_.gravity_mps2;
}

void MahonyAhrs::Validate(const InertialSample& sample) const {
  const std::string at = "AHRS: inertial sample at t = " + std::to_string(sample.t_ns) + " ns";
  if (!sample.w_S_radps.allFinite()) throw Error(at + " has a non-finite angular rate");
  if (!sample.f_S_mps2.allFinite()) throw Error(at + " has a non-finite specific force");
  if (!has_previous_) return;
  if (sample.t_ns <= previous_t_ns_) {
    throw Error(at + ": time does not increase (previous sample at t = " +
                std::to_string(previous_t_ns_) + " ns)");
  }
  const double dt_s = NanosecondsToSeconds(sample.t_ns - previous_t_ns_);
  if (dt_s > options_.max_dt_s) {
    throw Error(at + ": gap of " + Format(dt_s) +
                " s since the previous sample exceeds max_dt_s = " + Format(options_.max_dt_s) +
                " s");
  }
}

OrientationSample MahonyAhrs::Update(const InertialSample& sample) {
  Validate(sample);  // before any state changes, so a rejected sample leaves the filter as is
  const OrientationSample out = initialized_ ? Propagate(sample) : Initialize(sample);
  has_previous_ = true;
  previous_t_ns_ = sample.t_ns;
  previous_w_S_radps_ = sample.w_S_radps;
  return out;
}

OrientationSample MahonyAhrs::Initialize(const InertialSample& sample) {
  accel_used_ = false;
  if (init_window_.empty()) init_start_t_ns_ = sample.t_ns;
  init_window_.push_back(sample);

  Eigen::Vector3d mean_f_S_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_w_S_radps = Eigen::Vector3d::Zero();
  for (const InertialSample& s : init_window_) {
    mean_f_S_mps2 += s.f_S_mps2;
    mean_w_S_radps += s.w_S_radps;
  }
  const double count = static_cast<double>(init_window_.size());
  mean_f_S_mps2 /= count;
  mean_w_S_radps /= count;

  // The mean specific force is the "up" reference only when its magnitude is that of gravity.
  const bool mean_trusted = AccelTrusted(mean_f_S_mps2.norm());
  if (mean_trusted) q_OS_ = TiltFromSpecificForce(mean_f_S_mps2);

  const double elapsed_s = NanosecondsToSeconds(sample.t_ns - init_start_t_ns_);
  if (elapsed_s >= options_.init_duration_s) {
    if (!mean_trusted) {
      // Not at rest (or in free fall): start a new window with the next sample.
      init_window_.clear();
    } else {
      double sum_squared_deviation = 0.0;
      for (const InertialSample& s : init_window_) {
        sum_squared_deviation += (s.w_S_radps - mean_w_S_radps).squaredNorm();
      }
      const double gyro_rms_radps = std::sqrt(sum_squared_deviation / count);
      if (options_.init_gyro_bias_at_rest &&
          gyro_rms_radps <= options_.init_rest_max_gyro_rms_radps) {
        gyro_bias_S_radps_ = mean_w_S_radps;
        if (gyro_bias_S_radps_.norm() > options_.max_gyro_bias_radps) {
          gyro_bias_S_radps_ *= options_.max_gyro_bias_radps / gyro_bias_S_radps_.norm();
        }
      }
      initialized_ = true;
      init_window_.clear();
      init_window_.shrink_to_fit();
    }
  }
  return OrientationSample{sample.t_ns, q_OS_};
}

OrientationSample MahonyAhrs::Propagate(const InertialSample& sample) {
  const double dt_s = NanosecondsToSeconds(sample.t_ns - previous_t_ns_);

  // Tilt error e_S = u_S × û_S (see the derivation at the top), zero when the accelerometer
  // is not trusted: the gyro alone carries the attitude through accelerated motion.
  Eigen::Vector3d e_S = Eigen::Vector3d::Zero();
  const double f_norm_mps2 = sample.f_S_mps2.norm();
  accel_used_ = AccelTrusted(f_norm_mps2);
  if (accel_used_) {
    const Eigen::Vector3d up_measured_S = sample.f_S_mps2 / f_norm_mps2;
    const Eigen::Vector3d up_estimated_S = q_OS_.conjugate() * Eigen::Vector3d::UnitZ();
    e_S = up_measured_S.cross(up_estimated_S);
  }

  // Integral term: b̂̇ = −ki·e, bounded in norm (anti-windup).
  gyro_bias_S_radps_ -= options_.ki_per_s2 * dt_s * e_S;
  const double bias_norm = gyro_bias_S_radps_.norm();
  if (bias_norm > options_.max_gyro_bias_radps) {
    gyro_bias_S_radps_ *= options_.max_gyro_bias_radps / bias_norm;
  }

  // The rate over [t_prev, t]: the mean of the two readings (exact for a rate changing
  // linearly about a fixed axis, and for a constant one), bias removed, plus the correction.
  // The angular velocity is in S, so the increment composes on the right.
  const Eigen::Vector3d w_S_radps =
      0.5 * (previous_w_S_radps_ + sample.w_S_radps) - gyro_bias_S_radps_ + options_.kp_per_s * e_S;
  q_OS_ = (q_OS_ * QuatFromRotationVector(w_S_radps * dt_s)).normalized();
  return OrientationSample{sample.t_ns, q_OS_};
}

std::vector<OrientationSample> RunAhrs(const std::vector<InertialSample>& samples,
                                       const AhrsOptions& options) {
  MahonyAhrs ahrs(options);
  std::vector<OrientationSample> out;
  out.reserve(samples.size());
  for (const InertialSample& sample : samples) {
    const OrientationSample q = ahrs.Update(sample);
    if (ahrs.initialized()) out.push_back(q);
  }
  return out;
}

}  // namespace mimic::core
