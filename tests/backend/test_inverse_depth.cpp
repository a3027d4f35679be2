// Inverse-depth features (backend/inverse_depth.h): the image model's Jacobians and the
// initialization's against central differences of the point model y^W = x0 + m(θ, φ)/ρ (an
// independent formula: the prediction projects ρ (x0 − p) + m instead), the conversion to a
// point keeping the mean and the covariance, and the linearity index against a hand-computed
// value.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "backend/ekf_state.h"
#include "backend/image_measurement.h"
#include "backend/inverse_depth.h"
#include "core/rotation.h"
#include "tests/numeric_diff.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

using test::CentralDifferences;
using test::RelativeError;

constexpr double kJacobianTolerance = 1e-6;  // relative (Frobenius) error
constexpr double kStep = 1e-6;
constexpr double kPixelStep_px = 1e-3;
constexpr double kSigmaPixel_px = 1.0;
constexpr int kTrials = 50;

Eigen::Vector3d Uniform3(std::mt19937* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

// The pixel of y^W from (p, q): the point model, used as the reference.
Eigen::VectorXd PixelOfPoint(const core::CameraModel& camera, const Eigen::Vector3d& p,
                             const Eigen::Vector4d& q, const Eigen::Vector3d& y) {
  const auto proj = ProjectWorldPoint(camera, p, q, y);
  EXPECT_TRUE(proj.has_value());
  return proj ? Eigen::VectorXd(proj->uv_px) : Eigen::VectorXd::Zero(2);
}

struct IdpScene {
  EkfState state;
  std::shared_ptr<InverseDepthFeature> feature;
};

// A camera at a random pose, looking at a feature anchored at another random centre, at an
// inverse depth of 0.2-2 1/m, placed so that it projects in front of the camera.
std::unique_ptr<IdpScene> RandomIdpScene(const core::CameraModel& camera, std::mt19937* rng) {
  std::uniform_real_distribution<double> rho(0.2, 2.0);
  std::uniform_real_distribution<double> u(20.0, camera.width_px() - 21.0);
  std::uniform_real_distribution<double> v(20.0, camera.height_px() - 21.0);
  InterfaceState x;
  x.p_WI_m = Uniform3(rng, 1.0);
  x.q_WI = core::QuatFromRotationVector(Uniform3(rng, 1.0));
  const Eigen::Vector3d y_W =
      x.p_WI_m + x.q_WI * ((1.0 / rho(*rng)) * camera.Unproject(Eigen::Vector2d(u(*rng), v(*rng))));
  const Eigen::Vector3d x0_W = x.p_WI_m + Uniform3(rng, 0.3);
  const Eigen::Vector3d ray = y_W - x0_W;
  InverseDepthFeature::Vector f;
  f << x0_W, InverseDepthFeature::Angles(ray), 1.0 / ray.norm();
  auto scene = std::unique_ptr<IdpScene>(new IdpScene{EkfState(x, InterfaceMatrix::Identity() * 1e-4), nullptr});
  scene->feature = scene->state.AddInverseDepthFeature(f, {}, 1e-4 * Eigen::Matrix<double, 6, 6>::Identity());
  return scene;
}

TEST(InverseDepth, PointOfTheParametersIsOnTheRay) {
  // m(θ, φ) is the unit ray and Angles its inverse, on W's axes as documented.
  const Eigen::Vector3d h = Eigen::Vector3d(0.3, -0.4, 0.8).normalized();
  const Eigen::Vector2d angles = InverseDepthFeature::Angles(h);
  EXPECT_LT((InverseDepthFeature::Direction(angles[0], angles[1]) - h).norm(), 1e-15);
  EXPECT_LT((InverseDepthFeature::Direction(0.0, 0.0) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((InverseDepthFeature::Direction(M_PI / 2, 0.0) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  // φ > 0 looks below the x-z plane (y up).
  EXPECT_LT(InverseDepthFeature::Direction(0.0, 0.1).y(), 0.0);
  InverseDepthFeature::Vector f;
  f << 1.0, 2.0, 3.0, angles, 0.25;
  EXPECT_LT((InverseDepthFeature::Point(f) - (Eigen::Vector3d(1.0, 2.0, 3.0) + 4.0 * h)).norm(), 1e-14);
}

TEST(InverseDepth, ImageJacobiansMatchCentralDifferencesOfThePointModel) {
  for (const auto& camera : {test::DavisonCamera(), test::EurocCamera()}) {
    std::mt19937 rng(57);
    double worst = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const auto scene = RandomIdpScene(*camera, &rng);
      const EkfState& state = scene->state;
      const auto pred = PredictInverseDepthFeature(state, *camera, *scene->feature, kSigmaPixel_px);
      ASSERT_TRUE(pred.has_value()) << "trial " << trial;
      const Eigen::Vector3d p = state.Value(state.p_WI());
      const Eigen::Vector4d q = state.Value(state.q_WI());
      const Eigen::VectorXd f = state.Value(*scene->feature);
      // The same pixel as the point model, and the same depth.
      EXPECT_LT((pred->uv_px - PixelOfPoint(*camera, p, q, InverseDepthFeature::Point(f))).norm(), 1e-9);
      const auto num_p = CentralDifferences(
          [&](const Eigen::VectorXd& pp) { return PixelOfPoint(*camera, pp, q, InverseDepthFeature::Point(f)); },
          p, kStep);
      const auto num_q = CentralDifferences(
          [&](const Eigen::VectorXd& qq) { return PixelOfPoint(*camera, p, qq, InverseDepthFeature::Point(f)); },
          q, kStep);
      const auto num_f = CentralDifferences(
          [&](const Eigen::VectorXd& ff) {
            return PixelOfPoint(*camera, p, q, InverseDepthFeature::Point(InverseDepthFeature::Vector(ff)));
          },
          f, kStep);
      ASSERT_EQ(pred->H.size(), 3u);
      EXPECT_EQ(pred->H[2].variable, scene->feature.get());
      const double e_p = RelativeError(pred->H[0].J, num_p);
      const double e_q = RelativeError(pred->H[1].J, num_q);
      const double e_f = RelativeError(pred->H[2].J, num_f);
      EXPECT_LT(e_p, kJacobianTolerance) << "trial " << trial;
      EXPECT_LT(e_q, kJacobianTolerance) << "trial " << trial;
      EXPECT_LT(e_f, kJacobianTolerance) << "trial " << trial;
      worst = std::max({worst, e_p, e_q, e_f});
    }
    std::cout << "worst relative error of the inverse-depth image Jacobians " << worst << "\n";
  }
}

TEST(InverseDepth, FeatureAtOrBeyondInfinityIsStillMeasured) {
  // ρ = 0 (a point at infinity) and ρ < 0 project as the direction m; the depth says "in front".
  const auto camera = test::DavisonCamera();
  InterfaceState x;
  EkfState state(x, InterfaceMatrix::Identity() * 1e-4);
  InverseDepthFeature::Vector f;
  f << 0.5, 0.0, 0.0, 0.1, -0.05, 0.0;
  const auto at_infinity = state.AddInverseDepthFeature(f, {}, 1e-4 * Eigen::Matrix<double, 6, 6>::Identity());
  const auto pred = PredictInverseDepthFeature(state, *camera, *at_infinity, kSigmaPixel_px);
  ASSERT_TRUE(pred.has_value());
  EXPECT_EQ(pred->depth_m, std::numeric_limits<double>::infinity());
  // Independent of the camera's position: the anchor's offset is multiplied by ρ = 0.
  const auto direction = ProjectWorldPoint(*camera, Eigen::Vector3d::Zero(), state.Value(state.q_WI()),
                                           InverseDepthFeature::Direction(f));
  ASSERT_TRUE(direction.has_value());
  EXPECT_LT((pred->uv_px - direction->uv_px).norm(), 1e-12);
  EXPECT_EQ(LinearityIndex(state, *at_infinity, Eigen::Vector3d::Zero()),
            std::numeric_limits<double>::infinity());
}

TEST(InverseDepth, InitializationJacobiansMatchCentralDifferences) {
  for (const auto& camera : {test::DavisonCamera(), test::EurocCamera()}) {
    std::mt19937 rng(61);
    std::uniform_real_distribution<double> u(20.0, camera->width_px() - 21.0);
    std::uniform_real_distribution<double> v(20.0, camera->height_px() - 21.0);
    const double rho0 = 0.5;
    for (int trial = 0; trial < kTrials; ++trial) {
      const Eigen::Vector3d p = Uniform3(&rng, 1.0);
      const Eigen::Vector4d q = core::QuatToWxyz(core::QuatFromRotationVector(Uniform3(&rng, 1.0)));
      const Eigen::Vector2d uv(u(rng), v(rng));
      const auto init = InverseDepthFromPixel(*camera, p, q, uv, rho0);
      ASSERT_TRUE(init.has_value());
      // Its point at 1/ρ0 projects back onto the pixel from where it was seen.
      EXPECT_LT((PixelOfPoint(*camera, p, q, InverseDepthFeature::Point(init->f_W)) - uv).norm(), 1e-6);
      EXPECT_LT((InverseDepthFeature::Point(init->f_W) - p).norm() - 1.0 / rho0, 1e-12);
      const auto f_of = [&](const Eigen::Vector3d& pp, const Eigen::Vector4d& qq,
                            const Eigen::Vector2d& uu) -> Eigen::VectorXd {
        return InverseDepthFromPixel(*camera, pp, qq, uu, rho0).value().f_W;
      };
      const auto num_p = CentralDifferences([&](const Eigen::VectorXd& pp) { return f_of(pp, q, uv); }, p, kStep);
      const auto num_q = CentralDifferences([&](const Eigen::VectorXd& qq) { return f_of(p, qq, uv); }, q, kStep);
      const auto num_uv =
          CentralDifferences([&](const Eigen::VectorXd& uu) { return f_of(p, q, uu); }, uv, kPixelStep_px);
      EXPECT_LT(RelativeError(init->J_p, num_p), kJacobianTolerance) << "trial " << trial;
      EXPECT_LT(RelativeError(init->J_q, num_q), kJacobianTolerance) << "trial " << trial;
      EXPECT_LT(RelativeError(init->J_uv, num_uv), kJacobianTolerance) << "trial " << trial;
    }
  }
}

TEST(InverseDepth, ConversionToAPointKeepsTheMeanAndTheCovariance) {
  // A feature correlated with the pose (added through the initialization's Jacobians), with a
  // ρ known to 1 %: the point replacing it has y = x0 + m/ρ, P_yy = J P_ff Jᵀ and the
  // cross-covariance with the pose J P_fp, J = ∂y/∂f checked numerically.
  const auto camera = test::DavisonCamera();
  InterfaceState x;
  x.p_WI_m = Eigen::Vector3d(0.2, -0.1, 0.3);
  x.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.1, 0.2, -0.05));
  InterfaceSigmas sigmas;
  sigmas.position_m = 0.05;
  sigmas.orientation_rad = 0.02;
  EkfState state(x, InterfaceCovariance(x.q_WI, sigmas));
  const auto feature = AddInverseDepthFromPixel(*camera, Eigen::Vector2d(120.0, 90.0), kSigmaPixel_px,
                                                0.4, 0.004, &state);
  ASSERT_NE(feature, nullptr);
  const InverseDepthFeature::Vector f = state.Value(*feature);
  const Eigen::MatrixXd P_ff = state.Covariance(*feature);
  const Eigen::MatrixXd P_fp = state.Covariance(*feature, state.p_WI());
  const Eigen::MatrixXd P_pp = state.Covariance(state.p_WI());
  const auto J = CentralDifferences(
      [](const Eigen::VectorXd& ff) -> Eigen::VectorXd {
        return InverseDepthFeature::Point(InverseDepthFeature::Vector(ff));
      },
      f, kStep);
  EXPECT_LT(RelativeError(InverseDepthFeature::dPoint_dFeature(f), J), kJacobianTolerance);

  const int dim_before = state.dim();
  const auto point = state.ReplaceInverseDepthByPoint(*feature);
  EXPECT_EQ(state.dim(), dim_before - 3);
  EXPECT_EQ(feature->index(), -1);
  EXPECT_LT((state.Value(*point) - InverseDepthFeature::Point(f)).norm(), 1e-12);
  const Eigen::MatrixXd P_yy = J * P_ff * J.transpose();
  EXPECT_LT((state.Covariance(*point) - P_yy).norm(), 1e-6 * P_yy.norm());
  const Eigen::MatrixXd P_yp = J * P_fp;
  EXPECT_LT((state.Covariance(*point, state.p_WI()) - P_yp).norm(), 1e-6 * P_yp.norm());
  // The pose's own covariance is untouched.
  EXPECT_LT((state.Covariance(state.p_WI()) - P_pp).norm(), 1e-15);
}

TEST(InverseDepth, LinearityIndexIsCiverasFormula) {
  // Anchor at the origin looking along z, ρ = 0.25 (4 m) with σ_ρ = 0.01: σ_d = 0.01/0.0625 =
  // 0.16 m. Seen from (1, 0, 0): d₁ = |(−1, 0, 4)| = √17, cos α = 4/√17, so
  // L = 4 · 0.16 / √17 · 4/√17 = 2.56/17 = 0.150588...
  InterfaceState x;
  EkfState state(x, InterfaceMatrix::Identity() * 1e-4);
  InverseDepthFeature::Vector f;
  f << 0.0, 0.0, 0.0, 0.0, 0.0, 0.25;
  Eigen::Matrix<double, 6, 6> N = 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
  N(5, 5) = 0.01 * 0.01;
  const auto feature = state.AddInverseDepthFeature(f, {}, N);
  EXPECT_NEAR(LinearityIndex(state, *feature, Eigen::Vector3d(1.0, 0.0, 0.0)), 2.56 / 17.0, 1e-12);
}

}  // namespace
}  // namespace mimic::backend
