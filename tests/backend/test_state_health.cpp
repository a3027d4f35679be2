// The health check flags non-finite values, negative variances, asymmetry and a non-unit
// quaternion, and accepts the legitimate zero variances (fixed known features).

#include "backend/state_health.h"

#include <gtest/gtest.h>

#include "core/rotation.h"

namespace mimic::backend {
namespace {

EkfState MakeState() {
  InterfaceState x;
  x.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.1, 0.2, 0.3));
  InterfaceSigmas s;
  s.position_m = s.orientation_rad = s.velocity_mps = 0.1;
  s.angular_velocity_radps = s.accel_mps2 = s.bias_mps2 = 0.1;
  return EkfState(x, InterfaceCovariance(x.q_WI, s));
}

TEST(StateHealth, FreshStateWithFixedKnownFeaturesIsHealthy) {
  EkfState state = MakeState();
  state.AddKnownPoint({0.61, 0.455, 2.0}, 0.0);
  const HealthReport report = CheckHealth(state);
  EXPECT_TRUE(report.ok()) << report.message;
  EXPECT_STREQ(HealthStatusName(report.status), "ok");
}

TEST(StateHealth, IdentityQuaternionWithZeroRadialVarianceIsHealthy) {
  // At q = 1 the renormalized P_qq has P_ww = 0 exactly: legitimate.
  InterfaceState x;
  InterfaceSigmas s;
  s.orientation_rad = 0.1;
  EkfState state(x, InterfaceCovariance(x.q_WI, s));
  EXPECT_EQ(state.Covariance(state.q_WI())(0, 0), 0.0);
  EXPECT_TRUE(CheckHealth(state).ok());
}

TEST(StateHealth, FlagsNonFiniteState) {
  EkfState state = MakeState();
  const auto y = state.AddKnownPoint({1, 2, 3}, 0.0);
  state.SetValue(*y, Eigen::Vector3d(1, std::nan(""), 3));
  const HealthReport report = CheckHealth(state);
  EXPECT_EQ(report.status, HealthStatus::kNonFiniteState);
  EXPECT_NE(report.message.find("y_W[1]"), std::string::npos) << report.message;
}

TEST(StateHealth, FlagsNonFiniteCovariance) {
  EkfState state = MakeState();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(state.dim(), 1);
  W(4, 0) = INFINITY;
  state.ApplyCorrection(Eigen::VectorXd::Zero(state.dim()), W);
  EXPECT_EQ(CheckHealth(state).status, HealthStatus::kNonFiniteCovariance);
}

TEST(StateHealth, FlagsNegativeVariance) {
  EkfState state = MakeState();
  state.AddPointFeature({1, 2, 3}, {}, -Eigen::Matrix3d::Identity());
  const HealthReport report = CheckHealth(state);
  EXPECT_EQ(report.status, HealthStatus::kNegativeVariance);
  EXPECT_NE(report.message.find("y_W"), std::string::npos) << report.message;
}

TEST(StateHealth, FlagsNonUnitQuaternion) {
  EkfState state = MakeState();
  state.SetValue(state.q_WI(), Eigen::Vector4d(1.0, 0.1, 0.0, 0.0));
  EXPECT_EQ(CheckHealth(state).status, HealthStatus::kQuaternionNotUnit);
}

}  // namespace
}  // namespace mimic::backend
