// The image model at the exposure t_c + t_d (backend/exposure_pose.h): the extrapolated pose
// against a closed form (constant velocity and turn rate), and the Jacobians of a point's
// prediction and of a new ray w.r.t. the whole state, time offset included, against central
// differences of the same model evaluated on perturbed states.

#include <gtest/gtest.h>

#include <random>

#include "backend/ekf_state.h"
#include "backend/ekf_update.h"
#include "backend/exposure_pose.h"
#include "backend/feature_initialization.h"
#include "backend/image_measurement.h"
#include "core/rotation.h"
#include "tests/numeric_diff.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

using L = InterfaceLayout;
using test::CentralDifferences;
using test::RelativeError;

constexpr double kJacobianTolerance = 1e-6;  // relative (Frobenius) error
constexpr double kStep = 1e-6;
constexpr double kSigmaPixel_px = 1.0;
constexpr int kTrials = 30;
// The state vector of these tests: x_I (19), t_d (1), then the feature.
constexpr int kTimeOffsetRow = L::kSize;
constexpr int kFeatureRow = L::kSize + 1;

Eigen::Vector3d Uniform3(std::mt19937* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

// A state of x_I, t_d and a point y^W, each set from z as it is (q not renormalized, so the
// differences see exactly the model the analytic Jacobians describe).
struct Scene {
  std::unique_ptr<EkfState> state;
  std::shared_ptr<TimeOffset> time_offset;
  std::shared_ptr<PointFeature> point;
};

Scene MakeScene(const Eigen::VectorXd& z) {
  Scene s;
  s.state = std::make_unique<EkfState>(InterfaceState::FromVector(z.head<L::kSize>()),
                                       1e-4 * InterfaceMatrix::Identity());
  EkfState& st = *s.state;
  st.SetValue(st.p_WI(), z.segment<3>(L::kPosition));
  st.SetValue(st.q_WI(), z.segment<4>(L::kOrientation));
  st.SetValue(st.v_W(), z.segment<3>(L::kVelocity));
  st.SetValue(st.w_W(), z.segment<3>(L::kAngularVelocity));
  st.SetValue(st.a_W(), z.segment<3>(L::kAcceleration));
  st.SetValue(st.b_W(), z.segment<3>(L::kAccelBias));
  s.time_offset = st.AddTimeOffset(z[kTimeOffsetRow], 1e-4);
  s.point = st.AddPointFeature(z.segment<3>(kFeatureRow), {}, 1e-4 * Eigen::Matrix3d::Identity());
  return s;
}

// A random moving camera with t_d in ±0.1 s and a point 1-4 m in front at the exposure.
Eigen::VectorXd RandomSceneVector(const core::CameraModel& camera, std::mt19937* rng) {
  std::uniform_real_distribution<double> depth(1.0, 4.0);
  std::uniform_real_distribution<double> t_d(-0.1, 0.1);
  std::uniform_real_distribution<double> u(20.0, camera.width_px() - 21.0);
  std::uniform_real_distribution<double> v(20.0, camera.height_px() - 21.0);
  Eigen::VectorXd z(kFeatureRow + 3);
  z.segment<3>(L::kPosition) = Uniform3(rng, 1.0);
  z.segment<4>(L::kOrientation) = core::QuatToWxyz(core::QuatFromRotationVector(Uniform3(rng, 1.0)));
  z.segment<3>(L::kVelocity) = Uniform3(rng, 1.0);
  z.segment<3>(L::kAngularVelocity) = Uniform3(rng, 2.0);
  z.segment<3>(L::kAcceleration) = Uniform3(rng, 3.0);
  z.segment<3>(L::kAccelBias) = Uniform3(rng, 0.1);
  z[kTimeOffsetRow] = t_d(*rng);
  z.segment<3>(kFeatureRow).setZero();
  const Scene s = MakeScene(z);
  const ExposurePose exposure = ExposurePoseOf(*s.state, s.time_offset.get());
  const Eigen::Vector3d dir_I = camera.Unproject(Eigen::Vector2d(u(*rng), v(*rng)));
  z.segment<3>(kFeatureRow) = exposure.p_WI_m + core::RotationMatrixFromWxyz(exposure.q_WI_wxyz) *
                                                    (depth(*rng) / dir_I.z() * dir_I);
  return z;
}

// Dense H over the test's state vector from the prediction's blocks.
Eigen::MatrixXd DenseJacobian(const EkfState& state, const std::vector<JacobianBlock>& blocks) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(blocks.front().J.rows(), state.dim());
  for (const JacobianBlock& b : blocks) H.middleCols(b.variable->index(), b.variable->size()) += b.J;
  return H;
}

TEST(ExposurePose, IsTheStatesPoseMovedOnByItsVelocityAndTurnRate) {
  InterfaceState x;
  x.p_WI_m = Eigen::Vector3d(0.5, -0.2, 1.0);
  x.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.1, 0.4, -0.2));
  x.v_W_mps = Eigen::Vector3d(0.3, 0.0, -0.6);
  x.w_W_radps = Eigen::Vector3d(0.0, 1.2, 0.3);  // a = 0: constant velocity and turn rate
  EkfState state(x, 1e-4 * InterfaceMatrix::Identity());
  const double t_d_s = -0.04;
  const auto offset = state.AddTimeOffset(t_d_s, 1e-4);
  const ExposurePose exposure = ExposurePoseOf(state, offset.get());
  EXPECT_LT((exposure.p_WI_m - (x.p_WI_m + t_d_s * x.v_W_mps)).norm(), 1e-15);
  const Eigen::Quaterniond q_expected = core::QuatFromRotationVector(t_d_s * x.w_W_radps) * x.q_WI;
  EXPECT_LT(core::QuatFromWxyz(exposure.q_WI_wxyz).angularDistance(q_expected), 1e-12);
  // Without a time offset: the state's own pose, and the two usual blocks.
  const ExposurePose at_stamp = ExposurePoseOf(state, nullptr);
  EXPECT_EQ(at_stamp.p_WI_m, x.p_WI_m);
  EXPECT_EQ(at_stamp.time_offset, nullptr);
  const auto blocks = ExposurePoseBlocks(state, at_stamp, Eigen::MatrixXd::Ones(2, 3),
                                         Eigen::MatrixXd::Ones(2, 4));
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].variable, &state.p_WI());
  EXPECT_EQ(blocks[1].variable, &state.q_WI());
}

// A point's prediction from the exposure pose against central differences of the same model
// on perturbed states, over kTrials random scenes; `gyro_range_radps` > 0: the rotation from a
// random gyro rate of that range per axis (filter.time_offset.rotation_from_gyro), 0: from
// the state's ω̂. Returns the worst relative error.
double CheckPointPredictionJacobians(unsigned seed, double gyro_range_radps) {
  const auto camera = test::EurocCamera();
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd z0 = RandomSceneVector(*camera, &rng);
    Eigen::Vector3d w_I_gyro = Eigen::Vector3d::Zero();
    const Eigen::Vector3d* gyro = nullptr;
    if (gyro_range_radps > 0.0) {
      w_I_gyro = Uniform3(&rng, gyro_range_radps);
      gyro = &w_I_gyro;
    }
    const Scene s = MakeScene(z0);
    const ExposurePose exposure = ExposurePoseOf(*s.state, s.time_offset.get(), gyro);
    const auto prediction = PredictPointFeature(*s.state, *camera, *s.point, kSigmaPixel_px, &exposure);
    if (!prediction) {
      // The scene puts the point in view at the state's extrapolation; the gyro's rotation
      // may turn it out.
      EXPECT_NE(gyro, nullptr) << "trial " << trial;
      continue;
    }
    const Eigen::MatrixXd H = DenseJacobian(*s.state, prediction->H);
    const auto uv = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      const Scene p = MakeScene(z);
      const ExposurePose e = ExposurePoseOf(*p.state, p.time_offset.get(), gyro);
      return PredictPointFeature(*p.state, *camera, *p.point, kSigmaPixel_px, &e)->uv_px;
    };
    const Eigen::MatrixXd H_numeric = CentralDifferences(uv, z0, kStep);
    const double error = RelativeError(H, H_numeric);
    worst = std::max(worst, error);
    EXPECT_LT(error, kJacobianTolerance) << "trial " << trial << "\nanalytic\n" << H
                                         << "\nnumeric\n" << H_numeric;
    // t_d is observable through the motion: its column is not zero.
    EXPECT_GT(H.col(kTimeOffsetRow).norm(), 0.0);
  }
  return worst;
}

TEST(ExposurePose, PointPredictionJacobiansMatchCentralDifferences) {
  RecordProperty("worst_relative_error", std::to_string(CheckPointPredictionJacobians(11, 0.0)));
}

// With the gyro's mean rate over the interval (filter.time_offset.rotation_from_gyro) the
// rotation over δ is the gyro's, applied in I, and q' depends on q and t_d, not on ω̂.
TEST(ExposurePose, GyroRotationIsTheMeasuredRateAppliedInTheInterfaceFrame) {
  InterfaceState x;
  x.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.1, 0.4, -0.2));
  x.w_W_radps = Eigen::Vector3d(0.0, 1.2, 0.3);  // not used for the rotation
  EkfState state(x, 1e-4 * InterfaceMatrix::Identity());
  const double t_d_s = -0.04;
  const auto offset = state.AddTimeOffset(t_d_s, 1e-4);
  const Eigen::Vector3d w_I_gyro(0.5, -0.3, 0.8);
  const ExposurePose exposure = ExposurePoseOf(state, offset.get(), &w_I_gyro);
  const Eigen::Quaterniond q_expected = x.q_WI * core::QuatFromRotationVector(t_d_s * w_I_gyro);
  EXPECT_LT(core::QuatFromWxyz(exposure.q_WI_wxyz).angularDistance(q_expected), 1e-12);
  EXPECT_EQ(exposure.dpose_dx_I.bottomRows<4>().middleCols<3>(L::kAngularVelocity).norm(), 0.0);
}

TEST(ExposurePose, GyroRotationJacobiansMatchCentralDifferences) {
  RecordProperty("worst_relative_error", std::to_string(CheckPointPredictionJacobians(12, 2.0)));
}

// A new ray from the exposure pose: its mean and its correlation blocks with the state.
TEST(ExposurePose, RayFromPixelJacobiansMatchCentralDifferences) {
  const auto camera = test::EurocCamera();
  std::mt19937 rng(12);
  const Eigen::Vector2d uv_px(200.0, 150.0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd z0 = RandomSceneVector(*camera, &rng).head(kFeatureRow);
    const auto ray = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
      Eigen::VectorXd full(kFeatureRow + 3);
      full << z, Eigen::Vector3d::Zero();
      const Scene p = MakeScene(full);
      const ExposurePose e = ExposurePoseOf(*p.state, p.time_offset.get());
      return RayFromPixel(*camera, e.p_WI_m, e.q_WI_wxyz, uv_px)->ray_W;
    };
    Eigen::VectorXd full(kFeatureRow + 3);
    full << z0, Eigen::Vector3d::Zero();
    const Scene s = MakeScene(full);
    const ExposurePose exposure = ExposurePoseOf(*s.state, s.time_offset.get());
    const auto init = RayFromPixel(*camera, exposure.p_WI_m, exposure.q_WI_wxyz, uv_px);
    ASSERT_TRUE(init.has_value());
    const Eigen::MatrixXd J =
        DenseJacobian(*s.state, ExposurePoseBlocks(*s.state, exposure, init->J_p, init->J_q))
            .leftCols(kFeatureRow);
    const Eigen::MatrixXd J_numeric = CentralDifferences(ray, z0, kStep);
    EXPECT_LT(RelativeError(J, J_numeric), kJacobianTolerance) << "trial " << trial;
  }
}

}  // namespace
}  // namespace mimic::backend

namespace mimic::backend {
namespace {

// Schmidt's consider update (ekf_update.h) against its definition: the optimal gain with the
// consider variable's row zeroed, x+ = x + K ν and the Joseph form (I − K H) P (I − K H)ᵀ + K R Kᵀ,
// computed densely here.
TEST(ConsiderUpdate, IsTheJosephFormOfTheGainWithoutTheConsiderRows) {
  InterfaceState x;
  x.p_WI_m = Eigen::Vector3d(0.1, 0.2, -0.3);
  std::srand(5);
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(L::kSize, L::kSize);
  EkfState state(x, 0.01 * A * A.transpose() + 1e-3 * InterfaceMatrix::Identity());
  const auto offset = state.AddTimeOffset(-0.02, 0.05 * 0.05);
  const auto point = state.AddPointFeature(Eigen::Vector3d(0.5, 0.0, 2.0),
                                           {{&state.p_WI(), Eigen::Matrix3d::Identity()}},
                                           1e-2 * Eigen::Matrix3d::Identity());
  // The time offset correlated with the pose, as the filter makes it.
  MeasurementStack correlate;
  correlate.Append(Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity(),
                   {{&state.p_WI(), Eigen::MatrixXd::Random(2, 3)}, {offset.get(), Eigen::MatrixXd::Random(2, 1) * 20.0}});
  ASSERT_EQ(Update(correlate, &state).status, EkfStatus::kOk);
  // A measurement of p, t_d and the point (2 rows).
  const Eigen::MatrixXd H_p = Eigen::MatrixXd::Random(2, 3), H_t = Eigen::MatrixXd::Random(2, 1) * 50.0,
                        H_y = Eigen::MatrixXd::Random(2, 3);
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d z(0.3, -0.2), h(0.0, 0.1);
  MeasurementStack stack;
  stack.Append(z, h, R, {{&state.p_WI(), H_p}, {offset.get(), H_t}, {point.get(), H_y}});

  const int n = state.dim();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, n);
  H.middleCols(state.p_WI().index(), 3) = H_p;
  H.middleCols(offset->index(), 1) = H_t;
  H.middleCols(point->index(), 3) = H_y;
  const Eigen::MatrixXd P = state.P();
  const Eigen::VectorXd x0 = state.x();
  const double t_d_before = state.Value(*offset)(0);
  const double var_before = state.Covariance(*offset)(0, 0);
  Eigen::MatrixXd K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
  K.row(offset->index()).setZero();
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(n, n) - K * H;
  const Eigen::MatrixXd P_expected = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  const Eigen::VectorXd x_expected = x0 + K * (z - h);

  ASSERT_EQ(Update(stack, &state, {offset.get()}).status, EkfStatus::kOk);
  EXPECT_EQ(state.Value(*offset)(0), t_d_before);
  EXPECT_NEAR(state.Covariance(*offset)(0, 0), var_before, 1e-15);
  // q_WI is renormalized after every update (with its Jacobian): compare the other rows.
  std::vector<int> rows = {offset->index()};
  for (int k = 0; k < 3; ++k) rows.push_back(state.p_WI().index() + k);
  for (int k = 0; k < 3; ++k) rows.push_back(point->index() + k);
  for (const int i : rows) {
    EXPECT_NEAR(state.x()[i], x_expected[i], 1e-12) << "x row " << i;
    for (const int j : rows) EXPECT_NEAR(state.P()(i, j), P_expected(i, j), 1e-12) << i << "," << j;
  }
}

}  // namespace
}  // namespace mimic::backend
