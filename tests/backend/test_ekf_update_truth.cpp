// The EKF update against truths that do not come from the code under test: a single update
// computed by hand (the numbers are in the test), the innovation each measurement model hands
// to the update (z − h, compared as a vector: the NIS is quadratic and blind to its sign), and
// the property that an update moves every predicted measurement toward what was measured.
//
// Bug classes these tests must catch (scripts/mutation.sh plants them): the innovation sign
// (z and h swapped in a measurement model), R dropped from S, the accelerometer bias dropped
// from the measurement prediction.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "backend/accel_measurement.h"
#include "backend/ekf_update.h"
#include "backend/image_measurement.h"
#include "backend/orientation_measurement.h"
#include "core/rotation.h"
#include "tests/backend/ekf_test_states.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

// test_states::SomeInterface with an accelerometer bias, so that h_a = a + b is not a.
InterfaceState AnInterface() {
  InterfaceState x = test_states::SomeInterface();
  x.b_W_mps2 = {0.05, -0.02, 0.01};
  return x;
}

InterfaceSigmas SigmasOf(double position_m) {
  InterfaceSigmas s = test_states::SomeSigmas();
  s.position_m = position_m;
  return s;
}

// Two rows measuring x and y of p_WI directly, numbers chosen to come out round:
//   P_pp = 0.1² I, R = diag(0.03, 0.01)  =>  S = diag(0.04, 0.02), K = diag(0.25, 0.5) on (x, y);
//   p = (0.05, −0.03), z = (0.45, 0.17)  =>  ν = (0.4, 0.2), p⁺ = (0.15, 0.07),
//   P⁺ = diag(0.0075, 0.005), NIS = 0.4²/0.04 + 0.2²/0.02 = 6.
TEST(EkfUpdateByHand, TwoRowsOnThePositionGiveTheHandComputedUpdate) {
  const InterfaceState x = AnInterface();
  EkfState state(x, InterfaceCovariance(x.q_WI, SigmasOf(0.1)));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, 3);
  J(0, 0) = 1.0;
  J(1, 1) = 1.0;
  const Eigen::Vector2d p_xy = x.p_WI_m.head<2>();
  MeasurementStack stack;
  stack.Append(Eigen::Vector2d(0.45, 0.17), p_xy, Eigen::Vector2d(0.03, 0.01).asDiagonal().toDenseMatrix(),
               {{&state.p_WI(), J}});
  const UpdateResult r = Update(stack, &state);
  ASSERT_EQ(r.status, EkfStatus::kOk);
  EXPECT_NEAR(r.innovation(0), 0.4, 1e-15);
  EXPECT_NEAR(r.innovation(1), 0.2, 1e-15);
  EXPECT_NEAR(r.S(0, 0), 0.04, 1e-15);
  EXPECT_NEAR(r.S(1, 1), 0.02, 1e-15);
  EXPECT_NEAR(r.S(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(r.nis, 6.0, 1e-12);
  const Eigen::Vector3d p = state.Value(state.p_WI());
  EXPECT_NEAR(p.x(), 0.15, 1e-15);
  EXPECT_NEAR(p.y(), 0.07, 1e-15);
  EXPECT_EQ(p.z(), x.p_WI_m.z());  // not measured, not correlated: untouched
  const Eigen::MatrixXd P_pp = state.Covariance(state.p_WI());
  EXPECT_NEAR(P_pp(0, 0), 0.0075, 1e-15);
  EXPECT_NEAR(P_pp(1, 1), 0.005, 1e-15);
  EXPECT_NEAR(P_pp(2, 2), 0.01, 1e-15);
  EXPECT_EQ(state.Value(state.v_W()), x.v_W_mps);
}

// The image model hands the update ν = z − h: a pixel measured 3 px right of and 2 px above
// the prediction is an innovation of (+3, −2), whatever the state.
TEST(EkfUpdateByHand, TheImageInnovationIsMeasuredMinusPredicted) {
  const InterfaceState x = AnInterface();
  EkfState state(x, InterfaceCovariance(x.q_WI, SigmasOf(0.05)));
  const auto camera = test::DavisonCamera();
  const auto feature = state.AddKnownPoint(Eigen::Vector3d(0.3, 0.2, 2.0), 0.0);
  const auto pred = PredictPointFeature(state, *camera, *feature, 1.0);
  ASSERT_TRUE(pred.has_value());
  MeasurementStack stack;
  AppendImageMeasurement(*pred, pred->uv_px + Eigen::Vector2d(3.0, -2.0), &stack);
  const Eigen::VectorXd nu = stack.Innovation();
  ASSERT_EQ(nu.size(), 2);
  EXPECT_NEAR(nu(0), 3.0, 1e-12);
  EXPECT_NEAR(nu(1), -2.0, 1e-12);
  // R = σ² I (σ = 1 px) is inside S: S − H P Hᵀ = R.
  EXPECT_NEAR((pred->S_px2 - InnovationCovariance(state, pred->H, Eigen::Matrix2d::Zero()))(0, 0),
              1.0, 1e-9);
  EXPECT_NEAR((pred->S_px2 - InnovationCovariance(state, pred->H, Eigen::Matrix2d::Zero()))(1, 1),
              1.0, 1e-9);
}

// h_a = a^W + b^W (paper Sec. III.B): a = (0.2, 0.1, 0), b = (0.05, −0.02, 0.01) predict
// (0.25, 0.08, 0.01); measured (0.3, 0.1, 0) that is ν = (0.05, 0.02, −0.01).
TEST(EkfUpdateByHand, TheAccelerometerPredictionIncludesTheBias) {
  const InterfaceState x = AnInterface();
  EXPECT_TRUE(PredictAcceleration(x.a_W_mps2, x.b_W_mps2)
                  .isApprox(Eigen::Vector3d(0.25, 0.08, 0.01), 1e-15));
  EkfState state(x, InterfaceCovariance(x.q_WI, SigmasOf(0.05)));
  MeasurementStack stack;
  AppendAccelerationMeasurement(state, Eigen::Vector3d(0.3, 0.1, 0.0), 0.5, &stack);
  EXPECT_LT((stack.Innovation() - Eigen::Vector3d(0.05, 0.02, -0.01)).norm(), 1e-15);
}

// For a linear measurement h(x) = H x the posterior residual is exactly z − H x⁺ = R S⁻¹ ν
// (ν − H K ν = (S − H P Hᵀ) S⁻¹ ν): strictly smaller than ν in the S⁻¹ norm and on ν's side.
// Random H, R, z over two variables (p_WI, v_W), random prior sigmas.
TEST(EkfUpdateProperty, ALinearUpdateLeavesTheResidualRInverseSTimesTheInnovation) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> sigma(0.02, 0.5);
  const auto random = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
    return m;
  };
  for (int trial = 0; trial < 50; ++trial) {
    const InterfaceState x = AnInterface();
    InterfaceSigmas s = SigmasOf(sigma(rng));
    s.velocity_mps = sigma(rng);
    EkfState state(x, InterfaceCovariance(x.q_WI, s));
    const int m = 1 + trial % 4;
    const Eigen::MatrixXd J_p = random(m, 3), J_v = random(m, 3), A = random(m, m);
    const Eigen::MatrixXd R = 0.01 * A * A.transpose() + 1e-3 * Eigen::MatrixXd::Identity(m, m);
    const auto predict = [&] {
      return Eigen::VectorXd(J_p * state.Value(state.p_WI()) + J_v * state.Value(state.v_W()));
    };
    const Eigen::VectorXd h0 = predict();
    const Eigen::VectorXd z = h0 + random(m, 1);
    MeasurementStack stack;
    stack.Append(z, h0, R, {{&state.p_WI(), J_p}, {&state.v_W(), J_v}});
    const UpdateResult r = Update(stack, &state);
    ASSERT_EQ(r.status, EkfStatus::kOk);
    const Eigen::VectorXd nu = z - h0;
    EXPECT_LT((r.innovation - nu).norm(), 1e-12) << trial;
    const Eigen::VectorXd residual = z - predict();
    const Eigen::VectorXd expected = R * r.S.ldlt().solve(nu);
    EXPECT_LT((residual - expected).norm(), 1e-9 * (1.0 + nu.norm())) << trial;
    EXPECT_GT(nu.dot(predict() - h0), 0.0) << trial;  // moved toward z
    EXPECT_LT(residual.dot(r.S.ldlt().solve(residual)), nu.dot(r.S.ldlt().solve(nu))) << trial;
  }
}

// Every real measurement model, through the update: the re-predicted measurement after the
// update is closer to z than the prediction before it (random states and measurements).
TEST(EkfUpdateProperty, EveryModelsUpdateMovesThePredictionTowardTheMeasurement) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto camera = test::DavisonCamera();
  const auto random3 = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  for (int trial = 0; trial < 30; ++trial) {
    InterfaceState x = AnInterface();
    x.p_WI_m = 0.1 * random3();
    x.q_WI = core::QuatFromRotationVector(0.1 * random3());
    x.a_W_mps2 = random3();
    x.b_W_mps2 = 0.1 * random3();
    EkfState state(x, InterfaceCovariance(x.q_WI, SigmasOf(0.05)));
    const Eigen::Vector3d y_W = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 2.0);
    const auto feature = state.AddKnownPoint(y_W, 0.0);
    // The image: a pixel up to 5 px from the prediction.
    {
      const auto before = PredictPointFeature(state, *camera, *feature, 1.0);
      ASSERT_TRUE(before.has_value());
      const Eigen::Vector2d z = before->uv_px + 5.0 * Eigen::Vector2d(u(rng), u(rng));
      MeasurementStack stack;
      AppendImageMeasurement(*before, z, &stack);
      const UpdateResult r = Update(stack, &state);
      ASSERT_EQ(r.status, EkfStatus::kOk);
      EXPECT_LT((r.innovation - (z - before->uv_px)).norm(), 1e-12) << trial;
      const auto after = PredictPointFeature(state, *camera, *feature, 1.0);
      ASSERT_TRUE(after.has_value());
      EXPECT_LT((z - after->uv_px).norm(), (z - before->uv_px).norm()) << trial;
    }
    // The accelerometer: a measurement up to 1 m/s² from the prediction.
    {
      const Eigen::Vector3d before =
          PredictAcceleration(state.interface_state().a_W_mps2, state.interface_state().b_W_mps2);
      const Eigen::Vector3d z = before + random3();
      MeasurementStack stack;
      AppendAccelerationMeasurement(state, z, 0.5, &stack);
      const UpdateResult r = Update(stack, &state);
      ASSERT_EQ(r.status, EkfStatus::kOk);
      EXPECT_LT((r.innovation - (z - before)).norm(), 1e-12) << trial;
      const Eigen::Vector3d after =
          PredictAcceleration(state.interface_state().a_W_mps2, state.interface_state().b_W_mps2);
      EXPECT_LT((z - after).norm(), (z - before).norm()) << trial;
    }
    // The orientation sensor: a rotation up to 0.05 rad from the estimate.
    {
      const Eigen::Quaterniond before = state.interface_state().q_WI;
      const Eigen::Quaterniond z = core::QuatFromRotationVector(0.05 * random3()) * before;
      MeasurementStack stack;
      AppendOrientationMeasurement(state, z, 3e-3, &stack);
      ASSERT_EQ(Update(stack, &state).status, EkfStatus::kOk);
      const Eigen::Quaterniond after = state.interface_state().q_WI;
      EXPECT_LT(after.angularDistance(z), before.angularDistance(z)) << trial;
    }
  }
}

}  // namespace
}  // namespace mimic::backend
