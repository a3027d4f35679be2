// The orientation sensor's noise models (backend/orientation_noise.h) against their
// definition: a reading is z = q(e^W) ⊗ q_true with e^W ~ N(0, Σ_θ^W).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "backend/orientation_noise.h"
#include "backend/smoother/residuals.h"
#include "core/rotation.h"

namespace mimic::backend {
namespace {

constexpr double kHeadingRad = 0.01745;  // the paper's Table I: 1 deg heading ...
constexpr double kTiltRad = 0.004363;    // ... and 0.25 deg tilt RMS

MeasurementNoiseOptions HeadingTilt() {
  MeasurementNoiseOptions n;
  n.sigma_orientation_heading_rad = kHeadingRad;
  n.sigma_orientation_tilt_rad = kTiltRad;
  return n;
}

TEST(OrientationNoise, IsotropicIsThePapersRq) {
  MeasurementNoiseOptions n;  // sigma_orientation 3e-3, no heading/tilt
  const Eigen::Quaterniond z = core::QuatFromRotationVector(Eigen::Vector3d(0.3, -1.1, 0.4));
  EXPECT_TRUE(OrientationMeasurementCovariance(n, z).isApprox(
      n.sigma_orientation * n.sigma_orientation * Eigen::Matrix4d::Identity(), 1e-15));
  EXPECT_TRUE(OrientationErrorCovariance_W(n).isApprox(
      4.0 * n.sigma_orientation * n.sigma_orientation * Eigen::Matrix3d::Identity(), 1e-15));
}

// Monte Carlo of the definition: the sample covariance of the components of q(e) ⊗ z, e drawn
// with heading about y^W and tilt about x^W, z^W, is R_q (up to the norm direction, which no
// small rotation reaches and which R_q gives a small variance of its own).
TEST(OrientationNoise, HeadingTiltRqIsTheCovarianceOfRotatedReadings) {
  const MeasurementNoiseOptions n = HeadingTilt();
  const Eigen::Quaterniond z = core::QuatFromRotationVector(Eigen::Vector3d(0.5, 2.0, -0.3));
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  constexpr int kDraws = 200000;
  const Eigen::Vector4d z_wxyz = core::QuatToWxyz(z);
  Eigen::Matrix4d sample = Eigen::Matrix4d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    const Eigen::Vector3d e(kTiltRad * normal(rng), kHeadingRad * normal(rng), kTiltRad * normal(rng));
    const Eigen::Vector4d d = core::QuatToWxyz(core::QuatFromRotationVector(e) * z) - z_wxyz;
    sample += d * d.transpose();
  }
  sample /= kDraws;
  const Eigen::Matrix4d R = OrientationMeasurementCovariance(n, z);
  // Projected off the norm direction, where the model's extra variance lives.
  const Eigen::Matrix4d P = Eigen::Matrix4d::Identity() - z_wxyz * z_wxyz.transpose();
  const Eigen::Matrix4d expected = P * R * P, measured = P * sample * P;
  EXPECT_LT((measured - expected).norm() / expected.norm(), 0.02);
  // Positive definite, as an EKF update needs.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(R).eigenvalues().minCoeff(), 0.0);
}

// The smoother's orientation residual with that covariance is white: r = L⁻¹ θ.
TEST(OrientationNoise, SmootherResidualWhitensHeadingAndTilt) {
  const MeasurementNoiseOptions n = HeadingTilt();
  const Eigen::Quaterniond z = core::QuatFromRotationVector(Eigen::Vector3d(0.2, 0.7, 0.1));
  const auto cost = smoother::MakeOrientationCost(z, OrientationErrorCovariance_W(n));
  const Eigen::Vector3d theta(0.5 * kTiltRad, 2.0 * kHeadingRad, -kTiltRad);
  const Eigen::Vector4d q = core::QuatToWxyz(core::QuatFromRotationVector(theta) * z);
  const double dtheta_WO[3] = {0.0, 0.0, 0.0};
  const double* parameters[] = {q.data(), dtheta_WO};
  Eigen::Vector3d r;
  ASSERT_TRUE(cost->Evaluate(parameters, r.data(), nullptr));
  EXPECT_NEAR(r[0], 0.5, 1e-6);
  EXPECT_NEAR(r[1], 2.0, 1e-6);
  EXPECT_NEAR(r[2], -1.0, 1e-6);
}

}  // namespace
}  // namespace mimic::backend
