// The smoother's residuals (backend/smoother/residuals.h), its rotation manifold and linear
// prior, and the world-frame accelerometer preintegration, checked against truth:
// - every Jacobian, taken to the tangent space (J_ambient · PlusJacobian), against central
//   differences of r(x ⊞ δ) at δ = 0, at random states far from the identity;
// - the manifold's Plus/Minus and their Jacobians against numerical derivatives and each other;
// - residual values at simulated truth (zero, or the closed-form expression);
// - the preintegrated Δp, Δv against closed-form integrals, and their covariance against a
//   Monte Carlo estimate.

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "backend/accel_measurement.h"
#include "backend/smoother/accel_preintegration.h"
#include "backend/smoother/linear_prior.h"
#include "backend/smoother/residuals.h"
#include "backend/smoother/rotation_manifold.h"
#include "core/camera.h"
#include "core/rotation.h"
#include "tests/backend/smoother_test_util.h"
#include "tests/numeric_diff.h"
#include "tests/test_calibrations.h"

namespace mimic::backend::smoother {
namespace {

using namespace test_util;  // NOLINT: the shared helpers of smoother_test_util.h

constexpr int kTrials = 20;  // random states per Jacobian test
constexpr double kGravity_mps2 = 9.81;

Eigen::Vector3d GaussianVector(std::mt19937* rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(*rng), n(*rng), n(*rng));
}

// ---- WorldRotationManifold ------------------------------------------------------------------

// Plus is q(θ) ⊗ q (left perturbation, full rotation vector): compared with Eigen's own
// angle-axis composition, an implementation independent of core/rotation.h.
TEST(WorldRotationManifold, PlusIsLeftRotationByTheFullRotationVector) {
  std::mt19937 rng(1);
  WorldRotationManifold manifold;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Quaterniond q = RandomRotation(&rng);
    const Eigen::Vector3d theta = UniformVector(&rng, kLargeAngle_rad);
    const Eigen::Quaterniond expected =
        Eigen::Quaterniond(Eigen::AngleAxisd(theta.norm(), theta.normalized())) * q;
    const Eigen::VectorXd x = Wxyz(q);
    Eigen::Vector4d plus;
    manifold.Plus(x.data(), theta.data(), plus.data());
    // q and −q are one rotation: compare the rotation matrices.
    const Eigen::Matrix3d R_plus = core::QuatFromWxyz(plus).toRotationMatrix();
    EXPECT_LT((R_plus - expected.toRotationMatrix()).norm(), 1e-12);
    EXPECT_NEAR(plus.norm(), 1.0, 1e-12);
  }
}

TEST(WorldRotationManifold, PlusJacobianMatchesNumericalDerivative) {
  std::mt19937 rng(2);
  WorldRotationManifold manifold;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd x = Wxyz(RandomRotation(&rng));
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> J;
    manifold.PlusJacobian(x.data(), J.data());
    const Eigen::MatrixXd numeric = CentralDifferences(
        [&](const Eigen::VectorXd& delta) { return ManifoldPlus(x, delta); },
        Eigen::VectorXd::Zero(3), kStep);
    EXPECT_LT(RelativeError(J, numeric), kJacobianTolerance) << "trial " << trial;
  }
}

// d Minus(y, x)/dy at y = x, in the ambient coordinates of y (y need not be unit off the
// sphere: Minus normalizes, which the analytic Jacobian must agree with along every direction).
TEST(WorldRotationManifold, MinusJacobianMatchesNumericalDerivative) {
  std::mt19937 rng(3);
  WorldRotationManifold manifold;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd x = Wxyz(RandomRotation(&rng));
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> J;
    manifold.MinusJacobian(x.data(), J.data());
    const Eigen::MatrixXd numeric = CentralDifferences(
        [&](const Eigen::VectorXd& y) {
          Eigen::VectorXd theta(3);
          manifold.Minus(y.data(), x.data(), theta.data());
          return theta;
        },
        x, kStep);
    EXPECT_LT(RelativeError(J, numeric), kJacobianTolerance) << "trial " << trial;
    // MinusJacobian is the left inverse of PlusJacobian on the tangent space.
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
    manifold.PlusJacobian(x.data(), P.data());
    EXPECT_LT((J * P - Eigen::Matrix3d::Identity()).norm(), 1e-12) << "trial " << trial;
  }
}

TEST(WorldRotationManifold, MinusUndoesPlus) {
  std::mt19937 rng(4);
  WorldRotationManifold manifold;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd x = Wxyz(RandomRotation(&rng));
    // Up to ±50° per axis: |δ| < π, where the rotation vector is unique.
    const Eigen::Vector3d delta = UniformVector(&rng, kLargeAngle_rad);
    Eigen::Vector4d y;
    manifold.Plus(x.data(), delta.data(), y.data());
    Eigen::Vector3d back;
    manifold.Minus(y.data(), x.data(), back.data());
    EXPECT_LT((back - delta).norm(), 1e-12) << "trial " << trial;
  }
}

// ---- ReprojectionCost -----------------------------------------------------------------------

constexpr double kSigmaPixel_px = 0.7;
constexpr double kImageMargin_px = 20.0;
constexpr double kMinDepth_m = 1.0, kMaxDepth_m = 5.0;
constexpr double kPixelOffset_px = 8.0;  // z away from the projection so r is not zero
constexpr double kMaxFocalError = 0.08;  // focal scales s drawn from [1 − this, 1 + this]

struct Scene {
  Eigen::Vector3d p_WI, p_W;
  Eigen::Quaterniond q_WI;
  Eigen::Vector2d z_px;
  double focal_scale = 1.0;
  Eigen::VectorXd FocalScale() const { return Eigen::VectorXd::Constant(1, focal_scale); }
};

// A pose and a point in front of it, inside the image (so the distortion matters), and a
// measurement a few pixels off the projection.
Scene RandomScene(const core::CameraModel& camera, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(kImageMargin_px, camera.width_px() - 1 - kImageMargin_px);
  std::uniform_real_distribution<double> v(kImageMargin_px,
                                           camera.height_px() - 1 - kImageMargin_px);
  std::uniform_real_distribution<double> depth(kMinDepth_m, kMaxDepth_m);
  Scene s;
  s.p_WI = UniformVector(rng, 2.0);
  s.q_WI = RandomRotation(rng);
  const Eigen::Vector3d y_I = camera.Unproject(Eigen::Vector2d(u(*rng), v(*rng))) * depth(*rng);
  s.p_W = s.p_WI + s.q_WI * y_I;
  Eigen::Vector2d uv;
  camera.Project(y_I, &uv);
  s.z_px = uv + UniformVector(rng, kPixelOffset_px).head<2>();
  s.focal_scale = 1.0 + UniformVector(rng, kMaxFocalError).x();
  return s;
}

struct NamedCamera {
  std::string name;
  std::unique_ptr<core::CameraModel> camera;
};

std::vector<NamedCamera> Cameras() {
  std::vector<NamedCamera> out;
  out.push_back({"davison", test::DavisonCamera()});
  out.push_back({"euroc", test::EurocCamera()});
  return out;
}

TEST(ReprojectionCost, TangentJacobiansMatchNumericalDerivatives) {
  for (const NamedCamera& c : Cameras()) {
    std::mt19937 rng(10);
    for (int trial = 0; trial < kTrials; ++trial) {
      const Scene s = RandomScene(*c.camera, &rng);
      const ReprojectionCost cost(*c.camera, s.z_px, kSigmaPixel_px);
      ExpectTangentJacobiansMatch(cost, {s.p_WI, Wxyz(s.q_WI), s.p_W, s.FocalScale()},
                                  {false, true, false, false},
                                  c.name + " trial " + std::to_string(trial));
    }
  }
}

// r = (π(R_WIᵀ (p_W − p_WI)) − z)/σ, with R_WI from Eigen (not core/rotation.h's quadratic form).
TEST(ReprojectionCost, ResidualIsWhitenedProjectionError) {
  for (const NamedCamera& c : Cameras()) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < kTrials; ++trial) {
      const Scene s = RandomScene(*c.camera, &rng);
      const ReprojectionCost cost(*c.camera, s.z_px, kSigmaPixel_px);
      const Eigen::VectorXd r =
          EvaluateResidual(cost, {s.p_WI, Wxyz(s.q_WI), s.p_W, Eigen::VectorXd::Ones(1)});
      ASSERT_EQ(r.size(), 2);
      Eigen::Vector2d uv;
      ASSERT_TRUE(c.camera->Project(s.q_WI.toRotationMatrix().transpose() * (s.p_W - s.p_WI), &uv));
      EXPECT_LT((r - (uv - s.z_px) / kSigmaPixel_px).norm(), 1e-9) << c.name << " trial " << trial;
    }
  }
}

// With s ≠ 1 the residual is the projection error of the camera whose fu, fv are s times the
// calibration's (a second camera built from the scaled calibration, so core/camera.cpp's own
// projection is the reference, not the cost's scaling about the principal point).
TEST(ReprojectionCost, FocalScaleIsTheCameraWithScaledFocalLengths) {
  const core::CameraCalibration calibration = test::EurocCalibration();
  const auto camera = core::MakeCamera(calibration);
  std::mt19937 rng(12);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Scene s = RandomScene(*camera, &rng);
    core::CameraCalibration scaled = calibration;
    scaled.fu_px *= s.focal_scale;
    scaled.fv_px *= s.focal_scale;
    const auto scaled_camera = core::MakeCamera(scaled);
    const ReprojectionCost cost(*camera, s.z_px, kSigmaPixel_px);
    const Eigen::VectorXd r = EvaluateResidual(cost, {s.p_WI, Wxyz(s.q_WI), s.p_W, s.FocalScale()});
    ASSERT_EQ(r.size(), 2);
    Eigen::Vector2d uv;
    const Eigen::Vector3d y_I = s.q_WI.toRotationMatrix().transpose() * (s.p_W - s.p_WI);
    ASSERT_TRUE(scaled_camera->Project(y_I, &uv));
    EXPECT_LT((r - (uv - s.z_px) / kSigmaPixel_px).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(ReprojectionCost, RejectsPointBehindCamera) {
  const auto camera = test::EurocCamera();
  const ReprojectionCost cost(*camera, Eigen::Vector2d(300.0, 200.0), kSigmaPixel_px);
  const Eigen::VectorXd p_WI = Eigen::Vector3d::Zero();
  const Eigen::VectorXd behind = Eigen::Vector3d(0.0, 0.0, -2.0);  // z_I < 0 at q = identity
  EXPECT_EQ(EvaluateResidual(cost, {p_WI, Wxyz(Eigen::Quaterniond::Identity()), behind,
                                     Eigen::VectorXd::Ones(1)})
                .size(),
            0);
}

// ---- Orientation cost -----------------------------------------------------------------------

constexpr double kSigmaOrientation_rad = 6.0e-3;
constexpr double kAlignmentHalfRange_rad = 0.2;  // a non-zero alignment correction δθ_WO

TEST(OrientationCost, TangentJacobiansMatchNumericalDerivatives) {
  std::mt19937 rng(20);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Quaterniond z = RandomRotation(&rng);
    // q_WI tens of degrees away from the measurement, so the error is not near the identity.
    const Eigen::Quaterniond q_WI = RandomRotation(&rng) * z;
    const Eigen::VectorXd dtheta = UniformVector(&rng, kAlignmentHalfRange_rad);
    const auto cost = MakeOrientationCost(z, kSigmaOrientation_rad);
    ExpectTangentJacobiansMatch(*cost, {Wxyz(q_WI), dtheta}, {true, false},
                                "trial " + std::to_string(trial));
  }
}

TEST(OrientationCost, ZeroAtTruthAndWhitenedRotationErrorElsewhere) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Quaterniond z = RandomRotation(&rng);
    const Eigen::Vector3d dtheta = UniformVector(&rng, kAlignmentHalfRange_rad);
    const auto cost = MakeOrientationCost(z, kSigmaOrientation_rad);
    const Eigen::Quaterniond aligned = core::QuatFromRotationVector(dtheta) * z;
    // At truth, q_WI = q(δθ) ⊗ z: the residual vanishes.
    const Eigen::VectorXd r0 = EvaluateResidual(*cost, {Wxyz(aligned), dtheta});
    EXPECT_LT(r0.norm(), 1e-9) << "trial " << trial;
    // Rotated by a known error ε in W: r = ε/σ.
    const Eigen::Vector3d error = UniformVector(&rng, kLargeAngle_rad);
    const Eigen::Quaterniond q_WI = core::QuatFromRotationVector(error) * aligned;
    const Eigen::VectorXd r = EvaluateResidual(*cost, {Wxyz(q_WI), dtheta});
    EXPECT_LT((r - error / kSigmaOrientation_rad).norm() * kSigmaOrientation_rad, 1e-9)
        << "trial " << trial;
  }
}

// ---- Acceleration cost ----------------------------------------------------------------------

constexpr double kSampleRate_hz = 200.0;
constexpr core::Timestamp_ns kSamplePeriod_ns = 5'000'000;  // 200 Hz
constexpr double kSigmaAccel_mps2 = 0.5;
constexpr double kSigmaBiasRate_mps3 = 1.0e-3;

// A trajectory with acceleration linear in time (p cubic), which linear interpolation of the
// samples integrates exactly.
struct CubicTrajectory {
  Eigen::Vector3d p0, v0, a0, jerk;
  Eigen::Vector3d p(double t) const {
    return p0 + v0 * t + a0 * (t * t / 2.0) + jerk * (t * t * t / 6.0);
  }
  Eigen::Vector3d v(double t) const { return v0 + a0 * t + jerk * (t * t / 2.0); }
  Eigen::Vector3d a(double t) const { return a0 + jerk * t; }
};

CubicTrajectory RandomCubic(std::mt19937* rng) {
  return {UniformVector(rng, 1.0), UniformVector(rng, 1.0), UniformVector(rng, 3.0),
          UniformVector(rng, 5.0)};
}

// s = R(δθ)⁻¹ (a − g + b) at 200 Hz over [0, duration]: what the accelerometer reports in W
// with the current (wrong by δθ) alignment.
std::vector<WorldAccelSample> SampleAccel(const CubicTrajectory& trajectory, double duration_s,
                                          const Eigen::Vector3d& b_W,
                                          const Eigen::Vector3d& dtheta_WO) {
  const Eigen::Quaterniond q_align = core::QuatFromRotationVector(dtheta_WO);
  const Eigen::Vector3d g_W = GravityInWorld(kGravity_mps2);
  std::vector<WorldAccelSample> out;
  const int n = static_cast<int>(std::ceil(duration_s * kSampleRate_hz));
  for (int k = 0; k <= n; ++k) {
    WorldAccelSample s;
    s.t_ns = k * kSamplePeriod_ns;
    s.s_W_mps2 = q_align.conjugate() * (trajectory.a(core::NanosecondsToSeconds(s.t_ns)) - g_W + b_W);
    out.push_back(s);
  }
  return out;
}

TEST(AccelerationCost, TangentJacobiansMatchNumericalDerivatives) {
  std::mt19937 rng(30);
  for (int trial = 0; trial < kTrials; ++trial) {
    const CubicTrajectory trajectory = RandomCubic(&rng);
    const std::vector<WorldAccelSample> samples =
        SampleAccel(trajectory, 1.0, UniformVector(&rng, 0.2), Eigen::Vector3d::Zero());
    // Keyframes between samples (0.1234 s and 0.2789 s, not multiples of 5 ms).
    const PreintegratedAccel pre = PreintegrateAccel(samples, 123'400'000, 278'900'000,
                                                     kSigmaAccel_mps2);
    const auto cost = MakeAccelerationCost(pre, kGravity_mps2, kSigmaBiasRate_mps3);
    // An arbitrary state (not the truth) with a non-zero alignment.
    std::vector<Eigen::VectorXd> x;
    for (int b = 0; b < 6; ++b) x.push_back(UniformVector(&rng, 1.0));
    x.push_back(UniformVector(&rng, kAlignmentHalfRange_rad));
    ExpectTangentJacobiansMatch(*cost, x, std::vector<bool>(7, false),
                                "trial " + std::to_string(trial));
  }
}

// At the true p, v, b of both keyframes the residual vanishes, with and without an alignment
// correction (the samples then rotated by R(δθ)⁻¹, as a misaligned R̂^WO would report them).
TEST(AccelerationCost, ZeroAtTruthOfCubicTrajectory) {
  constexpr double kTruthTolerance = 1e-9;  // whitened: far below one σ
  std::mt19937 rng(31);
  for (const double alignment_half_range : {0.0, kAlignmentHalfRange_rad}) {
    for (int trial = 0; trial < kTrials; ++trial) {
      const CubicTrajectory trajectory = RandomCubic(&rng);
      const Eigen::Vector3d b_W = UniformVector(&rng, 0.2);
      const Eigen::Vector3d dtheta = alignment_half_range > 0.0
                                         ? UniformVector(&rng, alignment_half_range)
                                         : Eigen::Vector3d::Zero();
      const std::vector<WorldAccelSample> samples = SampleAccel(trajectory, 1.0, b_W, dtheta);
      // Keyframes between samples, and one pair exactly on samples.
      const std::pair<core::Timestamp_ns, core::Timestamp_ns> intervals[] = {
          {101'234'567, 253'456'789}, {200'000'000, 350'000'000}};
      for (const auto& [t_i, t_j] : intervals) {
        const PreintegratedAccel pre = PreintegrateAccel(samples, t_i, t_j, kSigmaAccel_mps2);
        const auto cost = MakeAccelerationCost(pre, kGravity_mps2, kSigmaBiasRate_mps3);
        const double ti = core::NanosecondsToSeconds(t_i), tj = core::NanosecondsToSeconds(t_j);
        const Eigen::VectorXd r = EvaluateResidual(
            *cost, {trajectory.p(ti), trajectory.v(ti), b_W, trajectory.p(tj), trajectory.v(tj),
                    b_W, dtheta});
        ASSERT_EQ(r.size(), 9);
        EXPECT_LT(r.norm(), kTruthTolerance)
            << "alignment " << alignment_half_range << " trial " << trial << " r " << r.transpose();
      }
    }
  }
}

// The bias walk part: (b_j − b_i)/(σ_b' √T), independent of the rest.
TEST(AccelerationCost, BiasWalkResidualIsWhitenedBiasChange) {
  std::mt19937 rng(32);
  const CubicTrajectory trajectory = RandomCubic(&rng);
  const Eigen::Vector3d b_W = UniformVector(&rng, 0.2);
  const std::vector<WorldAccelSample> samples =
      SampleAccel(trajectory, 1.0, b_W, Eigen::Vector3d::Zero());
  const core::Timestamp_ns t_i = 100'000'000, t_j = 300'000'000;
  const PreintegratedAccel pre = PreintegrateAccel(samples, t_i, t_j, kSigmaAccel_mps2);
  const auto cost = MakeAccelerationCost(pre, kGravity_mps2, kSigmaBiasRate_mps3);
  const Eigen::Vector3d walk(1e-4, -2e-4, 3e-4);
  const double ti = core::NanosecondsToSeconds(t_i), tj = core::NanosecondsToSeconds(t_j);
  // b_j moves only the bias-walk rows (the (Δp, Δv) rows use b_i).
  const Eigen::VectorXd r =
      EvaluateResidual(*cost, {trajectory.p(ti), trajectory.v(ti), b_W, trajectory.p(tj),
                               trajectory.v(tj), Eigen::Vector3d(b_W + walk),
                               Eigen::Vector3d::Zero()});
  EXPECT_LT(r.head<6>().norm(), 1e-9);
  const Eigen::Vector3d expected = walk / (kSigmaBiasRate_mps3 * std::sqrt(tj - ti));
  EXPECT_LT((r.tail<3>() - expected).norm(), 1e-9 * expected.norm());
}

// With white noise of σ_a on every sample the whitened (Δp, Δv) rows are standard normal:
// their mean square over many draws is 1 (a check of the whitening, not only of the covariance).
TEST(AccelerationCost, WhitenedResidualHasUnitVarianceUnderSampleNoise) {
  constexpr int kDraws = 2000;
  constexpr double kMeanSquareTolerance = 0.1;  // 6·2000 squares: σ of the mean ≈ 0.013
  std::mt19937 rng(33);
  const CubicTrajectory trajectory = RandomCubic(&rng);
  const Eigen::Vector3d b_W = UniformVector(&rng, 0.2);
  const std::vector<WorldAccelSample> truth =
      SampleAccel(trajectory, 1.0, b_W, Eigen::Vector3d::Zero());
  const core::Timestamp_ns t_i = 101'234'567, t_j = 253'456'789;
  const double ti = core::NanosecondsToSeconds(t_i), tj = core::NanosecondsToSeconds(t_j);
  double sum_squares = 0.0;
  for (int draw = 0; draw < kDraws; ++draw) {
    std::vector<WorldAccelSample> noisy = truth;
    for (WorldAccelSample& s : noisy) s.s_W_mps2 += GaussianVector(&rng, kSigmaAccel_mps2);
    const auto cost = MakeAccelerationCost(PreintegrateAccel(noisy, t_i, t_j, kSigmaAccel_mps2),
                                           kGravity_mps2, kSigmaBiasRate_mps3);
    const Eigen::VectorXd r =
        EvaluateResidual(*cost, {trajectory.p(ti), trajectory.v(ti), b_W, trajectory.p(tj),
                                 trajectory.v(tj), b_W, Eigen::Vector3d::Zero()});
    sum_squares += r.head<6>().squaredNorm();
  }
  EXPECT_NEAR(sum_squares / (6.0 * kDraws), 1.0, kMeanSquareTolerance);
}

// ---- PreintegrateAccel ----------------------------------------------------------------------

// Samples of s(t) = s0 + s1 t at 200 Hz over [0, 1 s].
std::vector<WorldAccelSample> LinearSamples(const Eigen::Vector3d& s0, const Eigen::Vector3d& s1) {
  std::vector<WorldAccelSample> out;
  for (int k = 0; k <= static_cast<int>(kSampleRate_hz); ++k) {
    WorldAccelSample s;
    s.t_ns = k * kSamplePeriod_ns;
    s.s_W_mps2 = s0 + s1 * core::NanosecondsToSeconds(s.t_ns);
    out.push_back(s);
  }
  return out;
}

// For s(t) = s0 + s1 t over [t_i, t_j], T = t_j − t_i:
//   Δv = ∫ s = s(t_i) T + s1 T²/2,   Δp = ∫ (t_j − τ) s(τ) dτ = s(t_i) T²/2 + s1 T³/6.
TEST(PreintegrateAccel, ExactForConstantAndLinearSignals) {
  std::mt19937 rng(40);
  const std::pair<core::Timestamp_ns, core::Timestamp_ns> intervals[] = {
      {101'234'567, 253'456'789},  // both ends between samples
      {200'000'000, 350'000'000},  // both on samples
      {101'000'000, 103'500'000},  // shorter than one sample period, inside it
      {0, 1'000'000'000}};         // the whole record
  for (const bool linear : {false, true}) {
    const Eigen::Vector3d s0 = UniformVector(&rng, 10.0);
    const Eigen::Vector3d s1 = linear ? UniformVector(&rng, 20.0) : Eigen::Vector3d::Zero();
    const std::vector<WorldAccelSample> samples = LinearSamples(s0, s1);
    for (const auto& [t_i_ns, t_j_ns] : intervals) {
      const PreintegratedAccel pre = PreintegrateAccel(samples, t_i_ns, t_j_ns, kSigmaAccel_mps2);
      const double t_i = core::NanosecondsToSeconds(t_i_ns);
      const double T = core::NanosecondsToSeconds(t_j_ns - t_i_ns);
      const Eigen::Vector3d s_i = s0 + s1 * t_i;
      EXPECT_NEAR(pre.dt_s, T, 1e-15);
      EXPECT_LT((pre.dv_W_mps - (s_i * T + s1 * (T * T / 2.0))).norm(), 1e-12)
          << "linear " << linear << " [" << t_i_ns << ", " << t_j_ns << "]";
      EXPECT_LT((pre.dp_W_m - (s_i * (T * T / 2.0) + s1 * (T * T * T / 6.0))).norm(), 1e-12)
          << "linear " << linear << " [" << t_i_ns << ", " << t_j_ns << "]";
    }
  }
}

// Before the first and after the last sample the nearest one is held (header contract).
TEST(PreintegrateAccel, HoldsNearestSampleOutsideTheRecord) {
  std::vector<WorldAccelSample> samples(2);
  samples[0] = {100'000'000, Eigen::Vector3d(1.0, 2.0, 3.0)};
  samples[1] = {200'000'000, Eigen::Vector3d(1.0, 2.0, 3.0)};
  // [0, 300 ms]: constant (1, 2, 3) held on both sides.
  const PreintegratedAccel pre = PreintegrateAccel(samples, 0, 300'000'000, kSigmaAccel_mps2);
  const double T = 0.3;
  EXPECT_LT((pre.dv_W_mps - Eigen::Vector3d(1.0, 2.0, 3.0) * T).norm(), 1e-12);
  EXPECT_LT((pre.dp_W_m - Eigen::Vector3d(1.0, 2.0, 3.0) * (T * T / 2.0)).norm(), 1e-12);
}

// The stated covariance of (Δp, Δv) against the sample covariance of 4000 integrals of white
// noise of σ_a per sample: diagonal within 10 % (the sampling error of a variance from 4000
// draws is √(2/4000) ≈ 2.2 %), the Δp-Δv correlation within 0.05 (sampling error ≈ 0.016), and
// axes uncorrelated.
TEST(PreintegrateAccel, CovarianceMatchesMonteCarlo) {
  constexpr int kDraws = 4000;
  constexpr double kVarianceTolerance = 0.10;
  constexpr double kCorrelationTolerance = 0.05;
  std::mt19937 rng(41);
  const std::vector<WorldAccelSample> truth = LinearSamples(Eigen::Vector3d(0.0, 9.81, 0.0),
                                                            Eigen::Vector3d(1.0, -2.0, 0.5));
  const core::Timestamp_ns t_i = 101'234'567, t_j = 253'456'789;
  const PreintegratedAccel stated = PreintegrateAccel(truth, t_i, t_j, kSigmaAccel_mps2);
  Eigen::Matrix<double, 6, 6> second_moment = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  for (int draw = 0; draw < kDraws; ++draw) {
    std::vector<WorldAccelSample> noisy = truth;
    for (WorldAccelSample& s : noisy) s.s_W_mps2 += GaussianVector(&rng, kSigmaAccel_mps2);
    const PreintegratedAccel pre = PreintegrateAccel(noisy, t_i, t_j, kSigmaAccel_mps2);
    Eigen::Matrix<double, 6, 1> e;
    e << pre.dp_W_m - stated.dp_W_m, pre.dv_W_mps - stated.dv_W_mps;
    mean += e;
    second_moment += e * e.transpose();
  }
  mean /= kDraws;
  const Eigen::Matrix<double, 6, 6> covariance =
      (second_moment - kDraws * mean * mean.transpose()) / (kDraws - 1);
  const Eigen::Matrix<double, 6, 6>& P = stated.covariance;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(covariance(i, i) / P(i, i), 1.0, kVarianceTolerance) << "diagonal " << i;
  }
  for (int axis = 0; axis < 3; ++axis) {
    const int p = axis, v = 3 + axis;
    const double stated_correlation = P(p, v) / std::sqrt(P(p, p) * P(v, v));
    const double sampled_correlation =
        covariance(p, v) / std::sqrt(covariance(p, p) * covariance(v, v));
    EXPECT_NEAR(sampled_correlation, stated_correlation, kCorrelationTolerance) << "axis " << axis;
    for (int other = 0; other < 3; ++other) {
      if (other == axis) continue;
      EXPECT_EQ(P(axis, other), 0.0);
      EXPECT_EQ(P(axis, 3 + other), 0.0);
      EXPECT_EQ(P(3 + axis, 3 + other), 0.0);
    }
  }
}

// ---- LinearPriorCost ------------------------------------------------------------------------

constexpr int kPriorResiduals = 5;  // fewer rows than the 6 tangent columns: a rank-5 prior

struct PriorSetup {
  Eigen::VectorXd q_bar, x_bar;  // linearization point (rotation, R^3)
  Eigen::MatrixXd J;
  Eigen::VectorXd r0;
};

PriorSetup RandomPrior(std::mt19937* rng) {
  PriorSetup s;
  s.q_bar = Wxyz(RandomRotation(rng));
  s.x_bar = UniformVector(rng, 1.0);
  s.J = Eigen::MatrixXd::Random(kPriorResiduals, 6);
  s.r0 = Eigen::VectorXd::Random(kPriorResiduals);
  return s;
}

std::unique_ptr<LinearPriorCost> MakePrior(const PriorSetup& s, double* q_block, double* x_block) {
  std::vector<PriorBlock> blocks(2);
  blocks[0].parameters = q_block;
  blocks[0].rotation = true;
  blocks[0].linearization_point = s.q_bar;
  blocks[1].parameters = x_block;
  blocks[1].linearization_point = s.x_bar;
  return std::make_unique<LinearPriorCost>(std::move(blocks), s.J, s.r0);
}

TEST(LinearPriorCost, TangentJacobiansMatchNumericalDerivativesAwayFromLinearizationPoint) {
  std::mt19937 rng(50);
  for (int trial = 0; trial < kTrials; ++trial) {
    const PriorSetup s = RandomPrior(&rng);
    Eigen::Vector4d q_block;
    Eigen::Vector3d x_block;
    const auto cost = MakePrior(s, q_block.data(), x_block.data());
    // Tens of degrees and about a metre from x̄, where d θ(q ⊗ q̄⁻¹)/dq is far from identity.
    const Eigen::VectorXd q = ManifoldPlus(s.q_bar, UniformVector(&rng, kLargeAngle_rad));
    const Eigen::VectorXd x = s.x_bar + UniformVector(&rng, 1.0);
    ExpectTangentJacobiansMatch(*cost, {q, x}, {true, false}, "trial " + std::to_string(trial));
  }
}

// r = r₀ + J_q θ(q ⊗ q̄⁻¹) + J_x (x − x̄), with θ from Eigen's angle-axis.
TEST(LinearPriorCost, ResidualIsLinearInTangentDifference) {
  std::mt19937 rng(51);
  for (int trial = 0; trial < kTrials; ++trial) {
    const PriorSetup s = RandomPrior(&rng);
    Eigen::Vector4d q_block;
    Eigen::Vector3d x_block;
    const auto cost = MakePrior(s, q_block.data(), x_block.data());
    const Eigen::Vector3d theta = UniformVector(&rng, kLargeAngle_rad);
    const Eigen::Vector3d dx = UniformVector(&rng, 1.0);
    const Eigen::VectorXd q = ManifoldPlus(s.q_bar, theta);
    const Eigen::VectorXd x = s.x_bar + dx;
    const Eigen::AngleAxisd difference(core::QuatFromWxyz(q) *
                                       core::QuatFromWxyz(s.q_bar).conjugate());
    const Eigen::Vector3d theta_eigen = difference.angle() * difference.axis();
    EXPECT_LT((theta_eigen - theta).norm(), 1e-12);
    const Eigen::VectorXd expected = s.r0 + s.J.leftCols(3) * theta + s.J.rightCols(3) * dx;
    EXPECT_LT((EvaluateResidual(*cost, {q, x}) - expected).norm(), 1e-12) << "trial " << trial;
    // At the linearization point: r₀.
    EXPECT_LT((EvaluateResidual(*cost, {s.q_bar, s.x_bar}) - s.r0).norm(), 1e-12);
  }
}

// FromCovariance: J = Σ^(−1/2), so JᵀJ = Σ⁻¹ and r = 0 at the current values.
TEST(LinearPriorCost, FromCovarianceHasInverseCovarianceAsInformation) {
  std::mt19937 rng(52);
  Eigen::Vector4d q_block = Wxyz(RandomRotation(&rng));
  Eigen::Vector3d x_block = UniformVector(&rng, 1.0);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(6, 6);
  const Eigen::MatrixXd covariance = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(6, 6);
  std::vector<PriorBlock> blocks(2);
  blocks[0].parameters = q_block.data();
  blocks[0].rotation = true;
  blocks[0].linearization_point = q_block;
  blocks[1].parameters = x_block.data();
  blocks[1].linearization_point = x_block;
  const std::unique_ptr<LinearPriorCost> cost(
      LinearPriorCost::FromCovariance(std::move(blocks), covariance));
  ASSERT_EQ(cost->num_residuals(), 6);
  EXPECT_LT(EvaluateResidual(*cost, {q_block, x_block}).norm(), 1e-15);
  // The tangent Jacobian at x̄ is the prior's J (PlusJacobian turns the ambient one back).
  std::vector<const double*> parameters{q_block.data(), x_block.data()};
  Eigen::Matrix<double, 6, 4, Eigen::RowMajor> J_q;
  Eigen::Matrix<double, 6, 3, Eigen::RowMajor> J_x;
  double* jacobians[] = {J_q.data(), J_x.data()};
  Eigen::VectorXd r(6);
  ASSERT_TRUE(cost->Evaluate(parameters.data(), r.data(), jacobians));
  WorldRotationManifold manifold;
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus_jacobian;
  manifold.PlusJacobian(q_block.data(), plus_jacobian.data());
  Eigen::MatrixXd J(6, 6);
  J << J_q * plus_jacobian, J_x;
  EXPECT_LT(RelativeError(J.transpose() * J, covariance.inverse()), 1e-10);
}

}  // namespace
}  // namespace mimic::backend::smoother
