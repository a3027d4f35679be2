// The Mahony AHRS (core/ahrs.h): synthetic sequences with a known truth, and EuRoC V1_02's
// ground truth for tilt accuracy and yaw drift under real motion.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/ahrs.h"
#include "core/config.h"
#include "core/error.h"
#include "core/rotation.h"
#include "core/samples.h"
#include "core/text_table.h"
#include "core/trajectory.h"
#include "tests/test_data.h"
#include "tests/error_of.h"

namespace mimic::core {
namespace {

using test::ErrorOf;

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr Timestamp_ns kImuPeriod_ns = 5'000'000;  // 200 Hz, as EuRoC's imu0
constexpr Timestamp_ns kStart_ns = 1'000'000'000;

double WrapAngle(double a_rad) { return std::atan2(std::sin(a_rad), std::cos(a_rad)); }

// "Up" (+z of the gravity-aligned frame) expressed in S, for an attitude q_GS of S in any
// z-up frame G (O for the AHRS, W for EuRoC's ground truth).
Eigen::Vector3d UpInS(const Eigen::Quaterniond& q_GS) {
  return q_GS.conjugate() * Eigen::Vector3d::UnitZ();
}

// Angle between two directions, accurate for small angles too.
double AngleBetween_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Rotation angle of q_GS's heading about the vertical (the twist of q about z).
double YawOf_rad(const Eigen::Quaterniond& q) { return WrapAngle(2.0 * std::atan2(q.z(), q.w())); }

// A static sensor with attitude q_OS_true, gyro reading `w_S_radps` (bias only), at 200 Hz.
std::vector<InertialSample> StaticSequence(const Eigen::Quaterniond& q_OS_true,
                                           const Eigen::Vector3d& w_S_radps, double duration_s,
                                           double g_mps2) {
  const Eigen::Vector3d f_S_mps2 = q_OS_true.conjugate() * Eigen::Vector3d(0.0, 0.0, g_mps2);
  const int count = static_cast<int>(
      std::lround(duration_s * kNanosecondsPerSecond / static_cast<double>(kImuPeriod_ns)));
  std::vector<InertialSample> samples;
  for (int i = 0; i <= count; ++i) {
    samples.push_back({kStart_ns + i * kImuPeriod_ns, w_S_radps, f_S_mps2});
  }
  return samples;
}

// The slowest decay rate [1/s] of the linearized tilt-error dynamics s² + kp·s + ki = 0: the
// real part of the slower root (kp/2 when the roots are complex).
double SlowestDecayRate_per_s(const AhrsOptions& options) {
  const double kp = options.kp_per_s, ki = options.ki_per_s2;
  const double discriminant = kp * kp - 4.0 * ki;
  return discriminant > 0.0 ? 0.5 * (kp - std::sqrt(discriminant)) : 0.5 * kp;
}

Eigen::Quaterniond RollPitch(double roll_rad, double pitch_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

// ---- Options ---------------------------------------------------------------------------------

std::string WriteYaml(const test::ScopedTempDir& dir, const std::string& body) {
  const std::string path = dir.Join("ahrs.yaml");
  std::ofstream(path) << "%YAML:1.0\n" << body;
  return path;
}

TEST(AhrsOptions, LoadsValuesAndDefaults) {
  test::ScopedTempDir dir("ahrs_options_values");
  const std::string path = WriteYaml(
      dir, "ahrs:\n  kp_per_s: 0.75\n  ki_per_s2: 0.003\n  init_gyro_bias_at_rest: false\n");
  const ConfigFile file = ConfigFile::Open(path);
  const AhrsOptions options = LoadAhrsOptions(file.Root().Section("ahrs"));
  const AhrsOptions defaults;
  EXPECT_DOUBLE_EQ(options.kp_per_s, 0.75);
  EXPECT_DOUBLE_EQ(options.ki_per_s2, 0.003);
  EXPECT_FALSE(options.init_gyro_bias_at_rest);
  EXPECT_TRUE(defaults.init_gyro_bias_at_rest);
  EXPECT_DOUBLE_EQ(options.gravity_mps2, defaults.gravity_mps2);
  EXPECT_DOUBLE_EQ(options.accel_trust_fraction, defaults.accel_trust_fraction);
  EXPECT_DOUBLE_EQ(options.init_duration_s, defaults.init_duration_s);
  EXPECT_DOUBLE_EQ(options.max_dt_s, defaults.max_dt_s);
  EXPECT_NO_THROW(file.CheckAllKeysUsed());
}

TEST(AhrsOptions, RejectsOutOfRangeGainNamingTheKey) {
  test::ScopedTempDir dir("ahrs_options_range");
  const std::string path = WriteYaml(dir, "ahrs:\n  kp_per_s: -0.5\n");
  const ConfigFile file = ConfigFile::Open(path);
  const std::string message = ErrorOf([&] { LoadAhrsOptions(file.Root().Section("ahrs")); });
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("ahrs.kp_per_s"));
  EXPECT_THAT(message, HasSubstr("out of range"));
}

TEST(AhrsOptions, ConstructorRejectsOutOfRangeOptions) {
  AhrsOptions options;
  options.ki_per_s2 = -1.0;
  EXPECT_THAT(ErrorOf([&] { MahonyAhrs ahrs(options); }), HasSubstr("ki_per_s2"));
  options = AhrsOptions();
  options.max_dt_s = 0.0;
  EXPECT_THAT(ErrorOf([&] { MahonyAhrs ahrs(options); }), HasSubstr("max_dt_s"));
  EXPECT_EQ(ErrorOf([] { MahonyAhrs ahrs{AhrsOptions()}; }), "");
}

// ---- Initial tilt and the heading convention ----------------------------------------------

TEST(TiltFromSpecificForce, UpIsAlongPlusZAndHeadingFollowsSensorX) {
  const Eigen::Vector3d f_S(1.0, -2.0, 9.5);
  const Eigen::Quaterniond q_OS = TiltFromSpecificForce(f_S);
  const Eigen::Vector3d f_O = q_OS * f_S;
  EXPECT_NEAR(AngleBetween_rad(f_O, Eigen::Vector3d::UnitZ()), 0.0, 1e-12);
  // O's x axis is the horizontal projection of S's x: S's x in O has no y_O component and a
  // positive x_O one.
  const Eigen::Vector3d x_S_in_O = q_OS * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_S_in_O.y(), 0.0, 1e-12);
  EXPECT_GT(x_S_in_O.x(), 0.5);
  EXPECT_NEAR(q_OS.norm(), 1.0, 1e-12);
}

TEST(TiltFromSpecificForce, FallsBackToSensorYWhenSensorXIsVertical) {
  // S's x axis points up (EuRoC's IMU mounting is close to this); its horizontal projection
  // is degenerate, so y_O follows S's y instead.
  const Eigen::Vector3d f_S(9.8, 0.3, 0.3);
  ASSERT_LT(AngleBetween_rad(f_S, Eigen::Vector3d::UnitX()), kAhrsHeadingFallbackAngle_rad);
  const Eigen::Quaterniond q_OS = TiltFromSpecificForce(f_S);
  EXPECT_NEAR(AngleBetween_rad(q_OS * f_S, Eigen::Vector3d::UnitZ()), 0.0, 1e-12);
  const Eigen::Vector3d y_S_in_O = q_OS * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(y_S_in_O.x(), 0.0, 1e-12);
  EXPECT_GT(y_S_in_O.y(), 0.5);
  EXPECT_THAT(ErrorOf([] { TiltFromSpecificForce(Eigen::Vector3d::Zero()); }), HasSubstr("zero"));
}

// ---- Synthetic sequences ------------------------------------------------------------------

TEST(MahonyAhrs, StaticTiltInitializesToThatTilt) {
  const AhrsOptions options;
  const Eigen::Quaterniond q_OS_true = RollPitch(25.0 * kRadPerDeg, -40.0 * kRadPerDeg);
  MahonyAhrs ahrs(options);
  OrientationSample out;
  for (const InertialSample& s :
       StaticSequence(q_OS_true, Eigen::Vector3d::Zero(), 2.0 * options.init_duration_s,
                      options.gravity_mps2)) {
    out = ahrs.Update(s);
  }
  ASSERT_TRUE(ahrs.initialized());
  EXPECT_NEAR(AngleBetween_rad(UpInS(out.q_OS), UpInS(q_OS_true)), 0.0, 1e-9);
  // Output stays finite and unit.
  EXPECT_NEAR(out.q_OS.norm(), 1.0, 1e-12);
}

TEST(MahonyAhrs, StaticTiltConvergesFromAWrongStart) {
  // Initialized level, then the sensor reports a 50° tilt with no rate (as if the tilt had
  // happened unseen): only the proportional correction can bring the estimate there.
  AhrsOptions options;
  options.init_duration_s = 0.0;
  options.init_gyro_bias_at_rest = false;
  const double g = options.gravity_mps2;
  const Eigen::Quaterniond q_OS_true = RollPitch(30.0 * kRadPerDeg, 40.0 * kRadPerDeg);
  const double initial_error_rad = AngleBetween_rad(UpInS(q_OS_true), Eigen::Vector3d::UnitZ());
  ASSERT_GT(initial_error_rad, 45.0 * kRadPerDeg);

  MahonyAhrs ahrs(options);
  ahrs.Update({kStart_ns - kImuPeriod_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, g)});
  ASSERT_TRUE(ahrs.initialized());
  // Proportional term alone, tan(e/2) would decay as exp(−kp·t) (e_S = u × û has magnitude
  // sin e); the integral term winds up meanwhile and is unwound at the slowest decay rate of
  // the closed loop. Run for kDecays of those time constants.
  constexpr double kDecays = 12.0;
  const double duration_s = kDecays / SlowestDecayRate_per_s(options);
  const auto samples = StaticSequence(q_OS_true, Eigen::Vector3d::Zero(), duration_s, g);
  double error_after_1s_rad = -1.0;
  OrientationSample out;
  for (const InertialSample& s : samples) {
    out = ahrs.Update(s);
    if (s.t_ns == kStart_ns + SecondsToNanoseconds(1.0)) {
      error_after_1s_rad = AngleBetween_rad(UpInS(out.q_OS), UpInS(q_OS_true));
    }
  }
  EXPECT_TRUE(ahrs.accel_used());
  // Moving, but not instantly: the accelerometer is a slow reference.
  EXPECT_GT(error_after_1s_rad, 0.2 * initial_error_rad);
  EXPECT_LT(error_after_1s_rad, initial_error_rad);
  EXPECT_LT(AngleBetween_rad(UpInS(out.q_OS), UpInS(q_OS_true)), 0.01 * kRadPerDeg);
}

TEST(MahonyAhrs, ConstantRateAboutVerticalIntegratesToTheYaw) {
  // Level and tilted sensors turning at a constant rate about the vertical: the accelerometer
  // sees no tilt error, so the yaw of q_OS is the integral of the rate, exactly.
  AhrsOptions options;
  options.init_duration_s = 0.0;
  options.init_gyro_bias_at_rest = false;
  const double g = options.gravity_mps2;
  constexpr double kRate_radps = 0.7;
  constexpr double kDuration_s = 10.0;
  for (const Eigen::Quaterniond& q_OS_start :
       {Eigen::Quaterniond::Identity(), RollPitch(-20.0 * kRadPerDeg, 35.0 * kRadPerDeg)}) {
    SCOPED_TRACE(q_OS_start.coeffs().transpose());
    // Start heading per the AHRS's convention, so that q_OS(t0) is the initialized attitude.
    const Eigen::Quaterniond q_OS0 = TiltFromSpecificForce(UpInS(q_OS_start));
    const Eigen::Vector3d up_S = UpInS(q_OS0);
    MahonyAhrs ahrs(options);
    OrientationSample out;
    const int count = static_cast<int>(kDuration_s * kNanosecondsPerSecond / kImuPeriod_ns);
    for (int i = 0; i <= count; ++i) {
      const Timestamp_ns t_ns = kStart_ns + i * kImuPeriod_ns;
      const double t_s = NanosecondsToSeconds(t_ns - kStart_ns);
      // True attitude q_OS(t) = q_z(rate·t) ⊗ q_OS0; S's up axis stays up_S, and the rate in S
      // about the vertical is rate·up_S.
      const Eigen::Quaterniond q_OS_true =
          Eigen::Quaterniond(Eigen::AngleAxisd(kRate_radps * t_s, Eigen::Vector3d::UnitZ())) *
          q_OS0;
      out =
          ahrs.Update({t_ns, kRate_radps * up_S, q_OS_true.conjugate() * Eigen::Vector3d(0, 0, g)});
    }
    const double expected_yaw_rad = WrapAngle(kRate_radps * kDuration_s);
    const Eigen::Quaterniond q_delta = out.q_OS * q_OS0.conjugate();  // rotation in O since t0
    EXPECT_NEAR(WrapAngle(YawOf_rad(q_delta) - expected_yaw_rad), 0.0, 1e-9);
    EXPECT_NEAR(AngleBetween_rad(UpInS(out.q_OS), up_S), 0.0, 1e-9);
  }
}

TEST(MahonyAhrs, RampingRateIntegratesWithTheMeanOfConsecutiveReadings) {
  // Level, turning about z with a rate growing linearly, w(t) = α·t: yaw(T) = α·T²/2. The mean
  // of consecutive readings is exact for this; using one reading per interval is off by
  // α·dt·T/2 (2.5 mrad here).
  AhrsOptions options;
  options.init_duration_s = 0.0;
  options.init_gyro_bias_at_rest = false;
  constexpr double kAlpha_radps2 = 0.2;
  constexpr double kDuration_s = 5.0;
  MahonyAhrs ahrs(options);
  OrientationSample out;
  const int count = static_cast<int>(kDuration_s * kNanosecondsPerSecond / kImuPeriod_ns);
  for (int i = 0; i <= count; ++i) {
    const Timestamp_ns t_ns = kStart_ns + i * kImuPeriod_ns;
    const double t_s = NanosecondsToSeconds(t_ns - kStart_ns);
    out = ahrs.Update({t_ns, Eigen::Vector3d(0, 0, kAlpha_radps2 * t_s),
                       Eigen::Vector3d(0, 0, options.gravity_mps2)});
  }
  EXPECT_NEAR(WrapAngle(YawOf_rad(out.q_OS) - 0.5 * kAlpha_radps2 * kDuration_s * kDuration_s), 0.0,
              1e-9);
}

TEST(MahonyAhrs, IntegralTermEstimatesTheHorizontalGyroBias) {
  // A static tilted sensor whose gyro reads a constant bias; no seeding from the rest window,
  // so only the integral term can find it. Only the part perpendicular to gravity (in S) is
  // observable from the accelerometer; the vertical part must stay unestimated (zero).
  AhrsOptions options;
  options.init_gyro_bias_at_rest = false;
  const Eigen::Quaterniond q_OS_true = RollPitch(15.0 * kRadPerDeg, -25.0 * kRadPerDeg);
  const Eigen::Vector3d bias_S(0.012, -0.02, 0.015);
  // The error dynamics are s² + kp·s + ki; run for kDecays of their slowest time constant.
  constexpr double kDecays = 12.0;
  const auto samples = StaticSequence(q_OS_true, bias_S, kDecays / SlowestDecayRate_per_s(options),
                                      options.gravity_mps2);
  MahonyAhrs ahrs(options);
  OrientationSample out;
  for (const InertialSample& s : samples) out = ahrs.Update(s);

  const Eigen::Vector3d up_S = UpInS(q_OS_true);
  const auto horizontal = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v - v.dot(up_S) * up_S);
  };
  const Eigen::Vector3d estimate_S = ahrs.gyro_bias_estimate();
  ASSERT_GT(horizontal(bias_S).norm(), 0.01);
  EXPECT_LT((horizontal(estimate_S) - horizontal(bias_S)).norm(), 1e-5)
      << "estimate " << estimate_S.transpose() << " true " << bias_S.transpose();
  EXPECT_NEAR(estimate_S.dot(up_S), 0.0, 1e-9);
  // With the bias removed the tilt error returns to zero.
  EXPECT_LT(AngleBetween_rad(UpInS(out.q_OS), up_S), 0.001 * kRadPerDeg);
}

TEST(MahonyAhrs, RestWindowSeedsTheWholeGyroBias) {
  const AhrsOptions options;
  const Eigen::Vector3d bias_S(0.012, -0.02, 0.075);  // EuRoC's imu0 has ~0.076 rad/s on z
  MahonyAhrs ahrs(options);
  for (const InertialSample& s :
       StaticSequence(RollPitch(0.1, 0.2), bias_S, options.init_duration_s, options.gravity_mps2)) {
    ahrs.Update(s);
  }
  ASSERT_TRUE(ahrs.initialized());
  EXPECT_LT((ahrs.gyro_bias_estimate() - bias_S).norm(), 1e-12);
}

TEST(MahonyAhrs, GyroBiasEstimateIsBounded) {
  const AhrsOptions options;
  const Eigen::Vector3d rate_S(0.0, 0.0, 3.0 * options.max_gyro_bias_radps);
  MahonyAhrs ahrs(options);
  for (const InertialSample& s : StaticSequence(Eigen::Quaterniond::Identity(), rate_S,
                                                options.init_duration_s, options.gravity_mps2)) {
    ahrs.Update(s);
  }
  ASSERT_TRUE(ahrs.initialized());
  EXPECT_NEAR(ahrs.gyro_bias_estimate().norm(), options.max_gyro_bias_radps, 1e-12);
  EXPECT_NEAR(AngleBetween_rad(ahrs.gyro_bias_estimate(), rate_S), 0.0, 1e-12);
}

TEST(MahonyAhrs, NoBiasSeedWhenTurningDuringTheRestWindow) {
  const AhrsOptions options;
  auto samples = StaticSequence(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                                options.init_duration_s, options.gravity_mps2);
  // A turn about the vertical in the middle of the window: the accelerometer still looks like
  // rest, the gyro does not.
  for (std::size_t i = samples.size() / 2; i < samples.size(); ++i) {
    samples[i].w_S_radps.z() = 3.0 * options.init_rest_max_gyro_rms_radps;
  }
  MahonyAhrs ahrs(options);
  for (const InertialSample& s : samples) ahrs.Update(s);
  ASSERT_TRUE(ahrs.initialized());
  EXPECT_EQ(ahrs.gyro_bias_estimate(), Eigen::Vector3d::Zero());
}

TEST(MahonyAhrs, InitializationWaitsForGravityLikeSpecificForce) {
  const AhrsOptions options;
  const double g = options.gravity_mps2;
  MahonyAhrs ahrs(options);
  // A window of strong acceleration (|f| = 1.5 g) does not initialize; the next one at rest does.
  auto accelerating = StaticSequence(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                                     options.init_duration_s, 1.5 * g);
  for (const InertialSample& s : accelerating) ahrs.Update(s);
  EXPECT_FALSE(ahrs.initialized());
  Timestamp_ns t_ns = accelerating.back().t_ns;
  while (!ahrs.initialized() &&
         t_ns < accelerating.back().t_ns + 2 * SecondsToNanoseconds(options.init_duration_s)) {
    t_ns += kImuPeriod_ns;
    ahrs.Update({t_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d(g, 0, 0)});
  }
  EXPECT_TRUE(ahrs.initialized());
  EXPECT_NEAR(AngleBetween_rad(UpInS(ahrs.q_OS()), Eigen::Vector3d::UnitX()), 0.0, 1e-12);
}

TEST(MahonyAhrs, AccelGatingIgnoresLinearAcceleration) {
  // Level and still; then 2 s of a strong horizontal acceleration (|f| = 1.3 g, tilted 40°).
  // Gated, the attitude must not move; ungated (trust fraction at its maximum), it would.
  for (const bool gated : {true, false}) {
    SCOPED_TRACE(gated);
    AhrsOptions options;
    options.init_gyro_bias_at_rest = false;
    options.accel_trust_fraction = gated ? options.accel_trust_fraction : 0.9;
    const double g = options.gravity_mps2;
    MahonyAhrs ahrs(options);
    Timestamp_ns t_ns = kStart_ns;
    for (; !ahrs.initialized(); t_ns += kImuPeriod_ns) {
      ahrs.Update({t_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, g)});
    }
    const Eigen::Vector3d f_S(g * std::tan(40.0 * kRadPerDeg), 0.0, g);
    const double excess_fraction = std::abs(f_S.norm() - g) / g;
    ASSERT_EQ(excess_fraction > options.accel_trust_fraction, gated);
    const Timestamp_ns end_ns = t_ns + SecondsToNanoseconds(2.0);
    for (; t_ns <= end_ns; t_ns += kImuPeriod_ns) ahrs.Update({t_ns, Eigen::Vector3d::Zero(), f_S});
    const double tilt_deg =
        AngleBetween_rad(UpInS(ahrs.q_OS()), Eigen::Vector3d::UnitZ()) * kDegPerRad;
    if (gated) {
      EXPECT_FALSE(ahrs.accel_used());
      EXPECT_LT(tilt_deg, 1e-9);
    } else {
      EXPECT_TRUE(ahrs.accel_used());
      EXPECT_GT(tilt_deg, 5.0);
    }
  }
}

TEST(MahonyAhrs, RejectsNonFiniteInputAndStaysUsable) {
  const AhrsOptions options;
  const double g = options.gravity_mps2;
  MahonyAhrs ahrs(options);
  ahrs.Update({kStart_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, g)});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ErrorOf([&] {
                ahrs.Update({kStart_ns + kImuPeriod_ns, Eigen::Vector3d(0, nan, 0),
                             Eigen::Vector3d(0, 0, g)});
              }),
              HasSubstr("non-finite angular rate"));
  EXPECT_THAT(ErrorOf([&] {
                ahrs.Update({kStart_ns + kImuPeriod_ns, Eigen::Vector3d::Zero(),
                             Eigen::Vector3d(inf, 0, g)});
              }),
              HasSubstr("non-finite specific force"));
  // The rejected samples changed nothing: the same timestamp is still accepted.
  const OrientationSample out =
      ahrs.Update({kStart_ns + kImuPeriod_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, g)});
  EXPECT_TRUE(out.q_OS.coeffs().allFinite());
}

TEST(MahonyAhrs, RejectsTimeGoingBackwardsOrRepeatingOrGaps) {
  const AhrsOptions options;
  const double g = options.gravity_mps2;
  MahonyAhrs ahrs(options);
  const Eigen::Vector3d f_S(0, 0, g);
  ahrs.Update({kStart_ns, Eigen::Vector3d::Zero(), f_S});
  ahrs.Update({kStart_ns + kImuPeriod_ns, Eigen::Vector3d::Zero(), f_S});
  EXPECT_THAT(ErrorOf([&] {
                ahrs.Update({kStart_ns, Eigen::Vector3d::Zero(), f_S});
              }),
              HasSubstr("time does not increase"));
  EXPECT_THAT(ErrorOf([&] {
                ahrs.Update({kStart_ns + kImuPeriod_ns, Eigen::Vector3d::Zero(), f_S});
              }),
              HasSubstr("time does not increase"));
  const Timestamp_ns gap_ns = SecondsToNanoseconds(2.0 * options.max_dt_s);
  EXPECT_THAT(ErrorOf([&] {
                ahrs.Update({kStart_ns + kImuPeriod_ns + gap_ns, Eigen::Vector3d::Zero(), f_S});
              }),
              HasSubstr("exceeds max_dt_s"));
  EXPECT_EQ(ErrorOf([&] {
              ahrs.Update({kStart_ns + 2 * kImuPeriod_ns, Eigen::Vector3d::Zero(), f_S});
            }),
            "");
}

TEST(RunAhrs, EmitsOneSamplePerInputFromInitializationOn) {
  const AhrsOptions options;
  const auto samples =
      StaticSequence(RollPitch(0.2, -0.1), Eigen::Vector3d::Zero(), 1.0, options.gravity_mps2);
  const std::vector<OrientationSample> out = RunAhrs(samples, options);
  // The window covers init_duration_s, i.e. init_duration_s/period + 1 samples; the last of
  // them is the first output.
  const std::size_t window = static_cast<std::size_t>(std::lround(
                                 options.init_duration_s * kNanosecondsPerSecond / kImuPeriod_ns)) +
                             1;
  ASSERT_EQ(out.size(), samples.size() - window + 1);
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].t_ns, samples[i + window - 1].t_ns);
  }
  EXPECT_NEAR(AngleBetween_rad(UpInS(out.back().q_OS), UpInS(RollPitch(0.2, -0.1))), 0.0, 1e-9);

  std::vector<InertialSample> backwards = samples;
  std::swap(backwards[3], backwards[4]);
  EXPECT_THAT(ErrorOf([&] { RunAhrs(backwards, options); }), HasSubstr("time does not increase"));
}

// ---- EuRoC V1_02_medium against ground truth ------------------------------------------------

std::vector<InertialSample> ReadEurocImu(const std::string& path) {
  TableReader table(path, ',');
  std::vector<InertialSample> samples;
  while (table.Next()) {
    table.RequireFields(7);
    InertialSample s;
    s.t_ns = table.Int64(0);
    s.w_S_radps = Eigen::Vector3d(table.Double(1), table.Double(2), table.Double(3));
    s.f_S_mps2 = Eigen::Vector3d(table.Double(4), table.Double(5), table.Double(6));
    samples.push_back(s);
  }
  return samples;
}

// q_OS at t_ns, slerped between the bracketing AHRS outputs (t_ns within their range).
Eigen::Quaterniond InterpolateAt(const std::vector<OrientationSample>& ahrs, Timestamp_ns t_ns) {
  const auto after =
      std::lower_bound(ahrs.begin(), ahrs.end(), t_ns,
                       [](const OrientationSample& s, Timestamp_ns t) { return s.t_ns < t; });
  if (after->t_ns == t_ns || after == ahrs.begin()) return after->q_OS;
  const auto before = after - 1;
  const double u =
      static_cast<double>(t_ns - before->t_ns) / static_cast<double>(after->t_ns - before->t_ns);
  return before->q_OS.slerp(u, after->q_OS);
}

// Roll and pitch (ZYX Euler: R = Rz(yaw) Ry(pitch) Rx(roll)) of a body frame from its "up"
// expressed in that body frame: the third row of R is upᵀ, so
// pitch = −asin(up.x), roll = atan2(up.y, up.z).
struct RollPitchAngles {
  double roll_rad;
  double pitch_rad;
};
RollPitchAngles RollPitchFromUp(const Eigen::Vector3d& up_B) {
  return {std::atan2(up_B.y(), up_B.z()), -std::asin(std::clamp(up_B.x(), -1.0, 1.0))};
}

TEST(AhrsEuroc, TiltStaysWithin2DegreesOfGroundTruthOnV1_02) {
  MIMIC_REQUIRE_DATA();
  const std::vector<InertialSample> imu =
      ReadEurocImu(test::DataPath("euroc_v1_02_imu_gt/mav0/imu0/data.csv"));
  const std::vector<EurocGroundTruthSample> gt = ReadEurocGroundTruth(
      test::DataPath("euroc_v1_02_imu_gt/mav0/state_groundtruth_estimate0/data.csv"));
  ASSERT_GT(imu.size(), 7000u);  // 40 s at 200 Hz
  const AhrsOptions options;
  const std::vector<OrientationSample> ahrs = RunAhrs(imu, options);
  ASSERT_FALSE(ahrs.empty());
  // The same run sample by sample, for the final bias estimate (RunAhrs reports attitudes only).
  MahonyAhrs filter(options);
  for (const InertialSample& s : imu) filter.Update(s);
  const Eigen::Vector3d bias_S = filter.gyro_bias_estimate();
  ASSERT_TRUE(filter.q_OS().isApprox(ahrs.back().q_OS, 1e-15));

  // No settling is skipped: the ground truth starts 1 s after imu0 (the vehicle at rest), so
  // the AHRS has initialized on the rest window and run 0.8 s before the first comparison.
  std::vector<const EurocGroundTruthSample*> compared;
  for (const EurocGroundTruthSample& s : gt) {
    if (s.pose.t_ns >= ahrs.front().t_ns && s.pose.t_ns <= ahrs.back().t_ns) compared.push_back(&s);
  }
  ASSERT_GT(compared.size(), 1000u);  // ~38 s at 40 Hz

  // Roll and pitch are taken for the body frame B fixed to S that is level at the first
  // compared time (z_B up then): EuRoC's imu0 has x_S pointing about up, so the Euler roll and
  // pitch of S itself would sit near gimbal lock (pitch ≈ −70°) and exaggerate errors.
  const Eigen::Quaterniond q_W_S0 = compared.front()->pose.q_RB;
  const Eigen::Quaterniond q_BS = TiltFromSpecificForce(UpInS(q_W_S0));  // "O" of the truth at t0

  // R_WO = R_WS_gt(t0) · R_OS_ahrs(t0)ᵀ: the AHRS's frame O in the ground-truth world.
  const Eigen::Quaterniond q_WO =
      q_W_S0 * InterpolateAt(ahrs, compared.front()->pose.t_ns).conjugate();

  // The tilt error is the angle between the true and the estimated "up" in S; it needs no
  // R_WO. (Comparing R_WO·R_OS with R_WS instead would fold the AHRS's tilt error at t0 into
  // R_WO; at rest here the accelerometer and the ground truth disagree on "up" by about
  // 0.45°, which is the floor of the up-in-S error. That aligned error is reported too.)
  double max_tilt_rad = 0.0, max_roll_rad = 0.0, max_pitch_rad = 0.0, max_yaw_rad = 0.0;
  double max_aligned_tilt_rad = 0.0, sum_squared_tilt_rad2 = 0.0, final_yaw_rad = 0.0;
  Timestamp_ns worst_tilt_t_ns = 0;
  for (const EurocGroundTruthSample* s : compared) {
    const Eigen::Quaterniond q_WS_true = s->pose.q_RB;
    const Eigen::Quaterniond q_OS = InterpolateAt(ahrs, s->pose.t_ns);
    ASSERT_TRUE(q_OS.coeffs().allFinite());
    const Eigen::Vector3d up_true_S = UpInS(q_WS_true);
    const Eigen::Vector3d up_est_S = UpInS(q_OS);
    const double tilt_rad = AngleBetween_rad(up_true_S, up_est_S);
    if (tilt_rad > max_tilt_rad) {
      max_tilt_rad = tilt_rad;
      worst_tilt_t_ns = s->pose.t_ns;
    }
    sum_squared_tilt_rad2 += tilt_rad * tilt_rad;
    max_aligned_tilt_rad =
        std::max(max_aligned_tilt_rad, AngleBetween_rad(up_true_S, UpInS(q_WO * q_OS)));
    const RollPitchAngles truth = RollPitchFromUp(q_BS * up_true_S);
    const RollPitchAngles estimate = RollPitchFromUp(q_BS * up_est_S);
    max_roll_rad = std::max(max_roll_rad, std::abs(WrapAngle(estimate.roll_rad - truth.roll_rad)));
    max_pitch_rad = std::max(max_pitch_rad, std::abs(estimate.pitch_rad - truth.pitch_rad));
    // Heading error: the twist about z_W of the rotation from estimate to truth.
    final_yaw_rad = YawOf_rad(q_WS_true * (q_WO * q_OS).conjugate());
    max_yaw_rad = std::max(max_yaw_rad, std::abs(final_yaw_rad));
  }
  const double duration_s =
      NanosecondsToSeconds(compared.back()->pose.t_ns - compared.front()->pose.t_ns);
  const double rms_tilt_rad = std::sqrt(sum_squared_tilt_rad2 / compared.size());
  RecordProperty("max_tilt_error_deg", std::to_string(max_tilt_rad * kDegPerRad));
  RecordProperty("rms_tilt_error_deg", std::to_string(rms_tilt_rad * kDegPerRad));
  RecordProperty("max_aligned_tilt_error_deg", std::to_string(max_aligned_tilt_rad * kDegPerRad));
  RecordProperty("max_roll_error_deg", std::to_string(max_roll_rad * kDegPerRad));
  RecordProperty("max_pitch_error_deg", std::to_string(max_pitch_rad * kDegPerRad));
  RecordProperty("final_yaw_drift_deg", std::to_string(final_yaw_rad * kDegPerRad));
  RecordProperty("max_yaw_error_deg", std::to_string(max_yaw_rad * kDegPerRad));
  std::printf(
      "AHRS on euroc_v1_02_imu_gt over %.1f s (%zu ground-truth samples): max tilt error %.3f deg "
      "(%.2f s into the comparison), rms %.3f deg, after R_WO alignment %.3f deg; max roll error "
      "%.3f deg, max "
      "pitch error %.3f deg; yaw drift at the end "
      "%.3f deg (max |yaw error| %.3f deg); gyro bias estimate (%.5f, %.5f, %.5f) rad/s, "
      "ground truth (%.5f, %.5f, %.5f)\n",
      duration_s, compared.size(), max_tilt_rad * kDegPerRad,
      NanosecondsToSeconds(worst_tilt_t_ns - compared.front()->pose.t_ns),
      rms_tilt_rad * kDegPerRad, max_aligned_tilt_rad * kDegPerRad, max_roll_rad * kDegPerRad,
      max_pitch_rad * kDegPerRad, final_yaw_rad * kDegPerRad, max_yaw_rad * kDegPerRad, bias_S.x(),
      bias_S.y(), bias_S.z(), compared.back()->gyro_bias_radps.x(),
      compared.back()->gyro_bias_radps.y(), compared.back()->gyro_bias_radps.z());

  constexpr double kMaxTiltError_deg = 2.0;
  EXPECT_LT(max_tilt_rad * kDegPerRad, kMaxTiltError_deg);
  EXPECT_LT(max_roll_rad * kDegPerRad, kMaxTiltError_deg);
  EXPECT_LT(max_pitch_rad * kDegPerRad, kMaxTiltError_deg);
}

}  // namespace
}  // namespace mimic::core
