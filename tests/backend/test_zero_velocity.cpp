// The zero-velocity detector (backend/zero_velocity.h) on inertial samples generated here: at
// rest with the simulated unit's noise (its spec: 0.02 m/s²/√Hz, 0.002 rad/s/√Hz at 200 Hz), the
// gait of a walk (the simulator's 2 cm bob at 1.8 Hz), a slow head turn (0.2 rad/s), and the
// zero-velocity measurement's rows.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "backend/ekf_update.h"
#include "backend/zero_velocity.h"

namespace mimic::backend {
namespace {

constexpr double kRate_hz = 200.0;
constexpr double kAccelDensity = 0.02;   // m/s²/√Hz
constexpr double kGyroDensity = 0.002;   // rad/s/√Hz
constexpr double kSigmaAccel_mps2 = 0.5;  // the filter's models (configs/paper.yaml)
constexpr double kSigmaGyro_radps = 0.05;
constexpr double kGravity_mps2 = 9.81;

// 2 s of samples; `motion(t)` gives the specific force and rate without noise.
template <typename Motion>
StationarityDetector Feed(Motion motion, std::mt19937* rng) {
  ZeroVelocityOptions options;
  StationarityDetector detector(options, kSigmaAccel_mps2, kSigmaGyro_radps);
  std::normal_distribution<double> accel_noise(0.0, kAccelDensity * std::sqrt(kRate_hz));
  std::normal_distribution<double> gyro_noise(0.0, kGyroDensity * std::sqrt(kRate_hz));
  for (int k = 0; k < 2 * static_cast<int>(kRate_hz); ++k) {
    const double t_s = k / kRate_hz;
    core::InertialSample s;
    s.t_ns = static_cast<core::Timestamp_ns>(std::llround(t_s * 1e9));
    Eigen::Vector3d f, w;
    motion(t_s, &f, &w);
    s.f_S_mps2 = f + Eigen::Vector3d(accel_noise(*rng), accel_noise(*rng), accel_noise(*rng));
    s.w_S_radps = w + Eigen::Vector3d(gyro_noise(*rng), gyro_noise(*rng), gyro_noise(*rng));
    detector.Add(s);
  }
  return detector;
}

TEST(ZeroVelocity, AtRestWithTheSensorsNoise) {
  std::mt19937 rng(3);
  const auto detector = Feed(
      [](double, Eigen::Vector3d* f, Eigen::Vector3d* w) {
        *f = Eigen::Vector3d(0.0, kGravity_mps2, 0.0);
        *w = Eigen::Vector3d::Zero();
      },
      &rng);
  // E[T] = 3 (0.283/0.5)² + 3 (0.0283/0.05)² = 1.92.
  EXPECT_NEAR(detector.Statistic(), 1.92, 0.3);
  EXPECT_TRUE(detector.AtRest());
}

TEST(ZeroVelocity, NotAtRestWhileWalkingSlowlyOrTurning) {
  std::mt19937 rng(5);
  // The gait's bob: 2 cm at 1.8 Hz, (2π 1.8)² 0.02 = 2.56 m/s² of vertical acceleration,
  // adding 2.56²/2/0.5² = 13 to T; and a sway at twice the period. (Below about a third of
  // that amplitude, as where the gait fades in and out, the walk would pass for rest.)
  const double omega = 2.0 * M_PI * 1.8;
  const auto walking = Feed(
      [omega](double t, Eigen::Vector3d* f, Eigen::Vector3d* w) {
        *f = Eigen::Vector3d(0.3 * std::sin(0.5 * omega * t), kGravity_mps2 + 2.56 * std::sin(omega * t), 0.0);
        *w = Eigen::Vector3d::Zero();
      },
      &rng);
  EXPECT_FALSE(walking.AtRest()) << "T = " << walking.Statistic();
  // A slow head turn: 0.2 rad/s adds 0.2²/0.05² = 16.
  const auto turning = Feed(
      [](double, Eigen::Vector3d* f, Eigen::Vector3d* w) {
        *f = Eigen::Vector3d(0.0, kGravity_mps2, 0.0);
        *w = Eigen::Vector3d(0.0, 0.2, 0.0);
      },
      &rng);
  EXPECT_GT(turning.Statistic(), 16.0);
  EXPECT_FALSE(turning.AtRest());
}

TEST(ZeroVelocity, UndecidedUntilTheWindowIsFull) {
  StationarityDetector detector(ZeroVelocityOptions{}, kSigmaAccel_mps2, kSigmaGyro_radps);
  core::InertialSample s;
  s.f_S_mps2 = Eigen::Vector3d(0.0, kGravity_mps2, 0.0);
  for (int k = 0; k < 50; ++k) {  // 0.25 s of a 0.5 s window
    s.t_ns = static_cast<core::Timestamp_ns>(k * 5'000'000);
    detector.Add(s);
  }
  EXPECT_FALSE(detector.AtRest());
  EXPECT_EQ(detector.Statistic(), std::numeric_limits<double>::infinity());
}

TEST(ZeroVelocity, MeasurementIsTheVelocityWithIdentityJacobian) {
  InterfaceState x;
  x.v_W_mps = Eigen::Vector3d(0.3, -0.1, 0.2);
  InterfaceSigmas sigmas;
  sigmas.velocity_mps = 0.1;
  EkfState state(x, InterfaceCovariance(x.q_WI, sigmas));
  MeasurementStack stack;
  AppendZeroVelocityMeasurement(state, 0.01, &stack);
  EXPECT_EQ(stack.Innovation(), -x.v_W_mps);
  const Eigen::MatrixXd H = stack.DenseJacobian(state.dim());
  const Eigen::Matrix3d H_v = H.block<3, 3>(0, InterfaceLayout::kVelocity);
  EXPECT_EQ(H_v, Eigen::Matrix3d::Identity());
  EXPECT_EQ(H.norm(), std::sqrt(3.0));
  // One update pulls v to within its prior and the measurement's combination: v σ_z²/(σ_v²+σ_z²).
  ASSERT_EQ(Update(stack, &state).status, EkfStatus::kOk);
  const double shrink = 0.01 * 0.01 / (0.1 * 0.1 + 0.01 * 0.01);
  EXPECT_LT((state.Value(state.v_W()) - shrink * x.v_W_mps).norm(), 1e-9);
}

}  // namespace
}  // namespace mimic::backend
