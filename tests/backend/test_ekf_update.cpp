// The sparse EKF update against the dense textbook one, its effect on the covariance, the
// innovation statistics it reports, and the rejection of bad input without touching the state.

#include "backend/ekf_update.h"

#include <glog/logging.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <memory>
#include <random>

#include "backend/accel_measurement.h"
#include "backend/feature_initialization.h"
#include "backend/image_measurement.h"
#include "backend/orientation_measurement.h"
#include "backend/state_health.h"
#include "core/camera.h"
#include "core/camera_calibration.h"
#include "core/rotation.h"
#include "tests/backend/ekf_test_states.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

using test::DavisonCamera;

using L = InterfaceLayout;

constexpr double kSigmaPixel_px = 1.0;
constexpr double kSigmaOrientation = 3e-3;
constexpr double kSigmaAccel_mps2 = 0.5;

// The screen corners of the paper (x^W to the user's left), seen from near the origin.
const std::vector<Eigen::Vector3d> kScreenCorners_W = {
    {0.61, 0.455, 2.0}, {-0.61, 0.455, 2.0}, {-0.61, -0.455, 2.0}, {0.61, -0.455, 2.0}};

using test_states::SomeInterface;
using test_states::SomeSigmas;

struct Scenario {
  std::unique_ptr<EkfState> state;
  std::vector<std::shared_ptr<PointFeature>> known;
  std::vector<std::shared_ptr<PointFeature>> mapped;
  std::shared_ptr<RayFeature> ray;
};

Scenario MakeScenario(const core::CameraModel& camera) {
  Scenario s;
  const InterfaceState x = SomeInterface();
  s.state = std::make_unique<EkfState>(x, InterfaceCovariance(x.q_WI, SomeSigmas()));
  for (const auto& corner : kScreenCorners_W) s.known.push_back(s.state->AddKnownPoint(corner, 0.0));
  // Mapped features correlated with the pose, as if initialized from it.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(0.3, 0.7);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector2d uv(u(rng) * camera.width_px(), u(rng) * camera.height_px());
    const Eigen::Vector3d y_I = (1.5 + 0.5 * i) * camera.Unproject(uv);
    const Eigen::Vector3d y_W = x.p_WI_m + x.q_WI * y_I;
    s.mapped.push_back(s.state->AddPointFeature(
        y_W, {{&s.state->p_WI(), Eigen::MatrixXd::Identity(3, 3)}},
        0.02 * Eigen::Matrix3d::Identity()));
  }
  s.ray = AddRayFromPixel(camera, {120.0, 100.0}, kSigmaPixel_px, s.state.get());
  CHECK(s.ray != nullptr);
  return s;
}

// A stacked measurement: orientation, acceleration, and every visible point (pixels offset a
// little from the prediction so that the correction is not zero).
MeasurementStack FullMeasurement(const core::CameraModel& camera, const Scenario& s) {
  MeasurementStack stack;
  const EkfState& state = *s.state;
  AppendOrientationMeasurement(
      state, core::QuatFromRotationVector(Eigen::Vector3d(0.01, 0.0, -0.01)) * state.interface_state().q_WI,
      kSigmaOrientation, &stack);
  AppendAccelerationMeasurement(state, Eigen::Vector3d(0.3, 0.0, -0.1), kSigmaAccel_mps2, &stack);
  int i = 0;
  for (const auto* list : {&s.known, &s.mapped}) {
    for (const auto& point : *list) {
      const auto pred = PredictPointFeature(state, camera, *point, kSigmaPixel_px);
      CHECK(pred.has_value());
      AppendImageMeasurement(*pred, pred->uv_px + Eigen::Vector2d(0.5 * (i % 3) - 0.5, 0.3 * (i % 2)),
                             &stack);
      ++i;
    }
  }
  const auto ray_pred = PredictRayFeature(state, camera, *s.ray, 2.0, kSigmaPixel_px);
  CHECK(ray_pred.has_value());
  AppendImageMeasurement(*ray_pred, ray_pred->uv_px + Eigen::Vector2d(1.0, -1.0), &stack);
  return stack;
}

TEST(EkfUpdate, EqualsTheDenseTextbookUpdate) {
  const auto camera = DavisonCamera();
  Scenario s = MakeScenario(*camera);
  const MeasurementStack stack = FullMeasurement(*camera, s);
  const Eigen::VectorXd x0 = s.state->x();
  const Eigen::MatrixXd P0 = s.state->P();
  const int n = s.state->dim();

  const UpdateResult result = Update(stack, s.state.get());
  ASSERT_EQ(result.status, EkfStatus::kOk);

  // Dense: K = P Hᵀ S⁻¹, x⁺ = x + K ν, P⁺ = (I − K H) P; then the unit-norm variables are
  // renormalized with their Jacobian T: P ← T P Tᵀ.
  const Eigen::MatrixXd H = stack.DenseJacobian(n);
  const Eigen::MatrixXd R = stack.NoiseCovariance();
  const Eigen::MatrixXd S = H * P0 * H.transpose() + R;
  const Eigen::MatrixXd K = P0 * H.transpose() * S.inverse();
  const Eigen::VectorXd nu = stack.Innovation();
  Eigen::VectorXd x_ref = x0 + K * nu;
  Eigen::MatrixXd P_ref = (Eigen::MatrixXd::Identity(n, n) - K * H) * P0;
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  const int q = s.state->q_WI().index();
  T.block(q, q, 4, 4) = core::NormalizationJacobian(x_ref.segment<4>(q));
  x_ref.segment<4>(q).normalize();
  const int h = s.ray->index() + RayFeature::kDirectionOffset;
  const Eigen::Vector3d dir = x_ref.segment<3>(h);
  T.block(h, h, 3, 3) = (Eigen::Matrix3d::Identity() - dir.normalized() * dir.normalized().transpose()) / dir.norm();
  x_ref.segment<3>(h).normalize();
  P_ref = T * P_ref * T.transpose();

  EXPECT_LT((result.S - S).norm(), 1e-12 * S.norm());
  EXPECT_LT((result.innovation - nu).norm(), 1e-15);
  EXPECT_NEAR(result.nis, nu.dot(S.ldlt().solve(nu)), 1e-9 * result.nis);
  EXPECT_LT((s.state->x() - x_ref).norm(), 1e-12 * x_ref.norm());
  EXPECT_LT((s.state->P() - P_ref).norm(), 1e-10 * P_ref.norm());
  EXPECT_EQ(s.state->P(), s.state->P().transpose());
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.state->P()).eigenvalues();
  EXPECT_GE(eig.minCoeff(), -1e-9 * eig.maxCoeff());
  EXPECT_TRUE(CheckHealth(*s.state).ok()) << CheckHealth(*s.state).message;
  // The known features stay fixed.
  for (const auto& k : s.known) {
    EXPECT_EQ(Eigen::MatrixXd(s.state->Covariance(*k)), Eigen::MatrixXd::Zero(3, 3));
  }
}

TEST(EkfUpdate, PerfectMeasurementOfKnownFeaturesReducesThePoseCovariance) {
  const auto camera = DavisonCamera();
  const InterfaceState x = SomeInterface();
  EkfState state(x, InterfaceCovariance(x.q_WI, SomeSigmas()));
  std::vector<std::shared_ptr<PointFeature>> known;
  for (const auto& corner : kScreenCorners_W) known.push_back(state.AddKnownPoint(corner, 0.0));
  const Eigen::MatrixXd P_pose0 = state.JointCovariance({&state.p_WI(), &state.q_WI()});
  const Eigen::VectorXd x0 = state.x();
  MeasurementStack stack;
  for (const auto& k : known) {
    const auto pred = PredictPointFeature(state, *camera, *k, kSigmaPixel_px);
    ASSERT_TRUE(pred.has_value());
    ASSERT_TRUE(camera->IsInImage(pred->uv_px));
    AppendImageMeasurement(*pred, pred->uv_px, &stack);  // the truth is the estimate: ν = 0
  }
  const UpdateResult result = Update(stack, &state);
  ASSERT_EQ(result.status, EkfStatus::kOk);
  EXPECT_EQ(result.nis, 0.0);
  EXPECT_LT((state.x() - x0).norm(), 1e-15);  // nothing to correct
  const Eigen::MatrixXd P_pose = state.JointCovariance({&state.p_WI(), &state.q_WI()});
  // P⁺ ≤ P⁻ in the PSD order, and strictly smaller in trace.
  const Eigen::VectorXd reduction = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P_pose0 - P_pose).eigenvalues();
  EXPECT_GE(reduction.minCoeff(), -1e-15);
  const double trace_p0 = P_pose0.topLeftCorner(3, 3).trace();
  const double trace_q0 = P_pose0.bottomRightCorner(4, 4).trace();
  EXPECT_LT(state.Covariance(state.p_WI()).trace(), 0.5 * trace_p0);
  EXPECT_LT(state.Covariance(state.q_WI()).trace(), 0.5 * trace_q0);
}

TEST(EkfUpdate, RejectsNonFiniteInputWithoutTouchingTheState) {
  const auto camera = DavisonCamera();
  Scenario s = MakeScenario(*camera);
  const Eigen::VectorXd x0 = s.state->x();
  const Eigen::MatrixXd P0 = s.state->P();
  const auto pred = PredictPointFeature(*s.state, *camera, *s.mapped[0], kSigmaPixel_px);
  ASSERT_TRUE(pred.has_value());

  const auto expect_rejected = [&](const MeasurementStack& stack, const std::string& what) {
    const UpdateResult r = Update(stack, s.state.get());
    EXPECT_EQ(r.status, EkfStatus::kNonFiniteInput) << what;
    EXPECT_EQ(s.state->x(), x0) << what;
    EXPECT_EQ(s.state->P(), P0) << what;
  };
  {
    MeasurementStack stack;
    AppendImageMeasurement(*pred, Eigen::Vector2d(std::nan(""), 3.0), &stack);
    expect_rejected(stack, "NaN pixel");
  }
  {
    MeasurementStack stack;
    AppendOrientationMeasurement(*s.state, Eigen::Quaterniond(INFINITY, 0, 0, 0), kSigmaOrientation, &stack);
    expect_rejected(stack, "inf quaternion");
  }
  {
    MeasurementStack stack;
    AppendAccelerationMeasurement(*s.state, Eigen::Vector3d(0, 0, 0), std::nan(""), &stack);
    expect_rejected(stack, "NaN sigma");
  }
  {
    ImagePrediction bad = *pred;
    bad.H[1].J(0, 2) = INFINITY;
    MeasurementStack stack;
    AppendImageMeasurement(*pred, pred->uv_px, &stack);  // a good piece, then a bad one
    AppendImageMeasurement(bad, pred->uv_px, &stack);
    expect_rejected(stack, "inf Jacobian");
  }
}

TEST(EkfUpdate, RejectsAnInnovationCovarianceThatIsNotPositiveDefinite) {
  const auto camera = DavisonCamera();
  Scenario s = MakeScenario(*camera);
  const Eigen::VectorXd x0 = s.state->x();
  const Eigen::MatrixXd P0 = s.state->P();
  // A measurement of a known (fixed) feature's own position with zero noise: S = 0.
  MeasurementStack stack;
  stack.Append(Eigen::Vector3d(0.61, 0.455, 2.0), s.state->Value(*s.known[0]), Eigen::Matrix3d::Zero(),
               {{s.known[0].get(), Eigen::MatrixXd::Identity(3, 3)}});
  const UpdateResult r = Update(stack, s.state.get());
  EXPECT_EQ(r.status, EkfStatus::kNotPositiveDefinite);
  EXPECT_EQ(r.S.rows(), 3);
  EXPECT_EQ(s.state->x(), x0);
  EXPECT_EQ(s.state->P(), P0);
  // A negative "noise" as well.
  MeasurementStack negative;
  const auto pred = PredictPointFeature(*s.state, *camera, *s.mapped[0], kSigmaPixel_px);
  ASSERT_TRUE(pred.has_value());
  negative.Append(pred->uv_px, pred->uv_px, -1e6 * Eigen::Matrix2d::Identity(), pred->H);
  EXPECT_EQ(Update(negative, s.state.get()).status, EkfStatus::kNotPositiveDefinite);
  EXPECT_EQ(s.state->P(), P0);
}

TEST(EkfUpdate, ReportsSAndNisOfTheSingleFeaturePrediction) {
  const auto camera = DavisonCamera();
  Scenario s = MakeScenario(*camera);
  const auto pred = PredictPointFeature(*s.state, *camera, *s.mapped[2], kSigmaPixel_px);
  ASSERT_TRUE(pred.has_value());
  const Eigen::Vector2d z = pred->uv_px + Eigen::Vector2d(2.0, -1.0);
  MeasurementStack stack;
  AppendImageMeasurement(*pred, z, &stack);
  const UpdateResult r = Update(stack, s.state.get());
  ASSERT_EQ(r.status, EkfStatus::kOk);
  EXPECT_LT((r.S - pred->S_px2).norm(), 1e-12 * r.S.norm());
  const Eigen::Vector2d nu = z - pred->uv_px;
  EXPECT_NEAR(r.nis, nu.dot(pred->S_px2.inverse() * nu), 1e-12);
}

TEST(EkfUpdate, EmptyMeasurementIsANoOp) {
  const auto camera = DavisonCamera();
  Scenario s = MakeScenario(*camera);
  const Eigen::MatrixXd P0 = s.state->P();
  EXPECT_EQ(Update(MeasurementStack(), s.state.get()).status, EkfStatus::kOk);
  EXPECT_EQ(s.state->P(), P0);
}

TEST(EkfUpdate, RepeatedUpdatesKeepTheQuaternionUnitAndPHealthy) {
  const auto camera = DavisonCamera();
  Scenario s = MakeScenario(*camera);
  for (int k = 0; k < 50; ++k) {
    const MeasurementStack stack = FullMeasurement(*camera, s);
    ASSERT_EQ(Update(stack, s.state.get()).status, EkfStatus::kOk) << k;
    const HealthReport health = CheckHealth(*s.state);
    ASSERT_TRUE(health.ok()) << k << ": " << health.message;
  }
  EXPECT_NEAR(s.state->Value(s.state->q_WI()).norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace mimic::backend
