// The measurement models (orientation, acceleration, image of point and ray features) and the
// ray initialization: every analytic Jacobian against central differences, with both camera
// models (Davison's one-parameter radial camera and EuRoC's radial-tangential one), and the
// sparse innovation covariance against the dense H P Hᵀ + R.

#include <glog/logging.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "backend/accel_measurement.h"
#include "backend/ekf_update.h"
#include "backend/feature_initialization.h"
#include "backend/gyro_measurement.h"
#include "backend/image_measurement.h"
#include "backend/orientation_measurement.h"
#include "core/camera.h"
#include "core/camera_calibration.h"
#include "core/rotation.h"
#include "tests/numeric_diff.h"
#include "tests/test_calibrations.h"

namespace mimic::backend {
namespace {

using test::DavisonCamera;
using test::EurocCamera;

using test::CentralDifferences;
using test::RelativeError;

constexpr double kJacobianTolerance = 1e-6;  // relative (Frobenius) error
constexpr double kStep = 1e-6;               // central-difference step (m, quaternion units)
constexpr double kPixelStep_px = 1e-3;       // step for derivatives w.r.t. a pixel
constexpr int kTrials = 50;
constexpr double kImageMargin_px = 10.0;
constexpr double kMinDepth_m = 0.5, kMaxDepth_m = 5.0;
constexpr double kSigmaPixel_px = 1.0;

struct NamedCamera {
  std::string name;
  std::unique_ptr<core::CameraModel> camera;
};

std::vector<NamedCamera> Cameras() {
  std::vector<NamedCamera> out;
  out.push_back({"davison", DavisonCamera()});
  out.push_back({"euroc", EurocCamera()});
  return out;
}

Eigen::Vector3d UniformVector(std::mt19937* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

// A pixel inside the image (away from the border) and a depth.
Eigen::Vector2d RandomPixel(const core::CameraModel& camera, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(kImageMargin_px, camera.width_px() - 1 - kImageMargin_px);
  std::uniform_real_distribution<double> v(kImageMargin_px, camera.height_px() - 1 - kImageMargin_px);
  return Eigen::Vector2d(u(*rng), v(*rng));
}

struct Scene {
  Eigen::Vector3d p_WI;
  Eigen::Vector4d q_WI;
  Eigen::Vector3d y_W;
  Eigen::Vector2d uv_px;  // where y_W projects
};

Scene RandomScene(const core::CameraModel& camera, std::mt19937* rng) {
  Scene s;
  s.p_WI = UniformVector(rng, 2.0);
  s.q_WI = core::QuatToWxyz(core::QuatFromRotationVector(UniformVector(rng, 2.0)));
  s.uv_px = RandomPixel(camera, rng);
  std::uniform_real_distribution<double> depth(kMinDepth_m, kMaxDepth_m);
  const Eigen::Vector3d y_I = depth(*rng) * camera.Unproject(s.uv_px);  // z = depth
  s.y_W = s.p_WI + core::RotationMatrixFromWxyz(s.q_WI) * y_I;
  return s;
}

Eigen::Vector2d ProjectOrDie(const core::CameraModel& camera, const Eigen::Vector3d& p,
                             const Eigen::Vector4d& q, const Eigen::Vector3d& y) {
  const auto proj = ProjectWorldPoint(camera, p, q, y);
  CHECK(proj.has_value());
  return proj->uv_px;
}

// ---- Image: point features ----------------------------------------------------------------

TEST(ImageMeasurement, PointJacobiansMatchCentralDifferences) {
  for (const NamedCamera& c : Cameras()) {
    std::mt19937 rng(17);
    double worst = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const Scene s = RandomScene(*c.camera, &rng);
      const auto proj = ProjectWorldPoint(*c.camera, s.p_WI, s.q_WI, s.y_W);
      ASSERT_TRUE(proj.has_value());
      EXPECT_LT((proj->uv_px - s.uv_px).norm(), 1e-6) << c.name;
      const auto num_p = CentralDifferences(
          [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return ProjectOrDie(*c.camera, p, s.q_WI, s.y_W); },
          s.p_WI, kStep);
      const auto num_q = CentralDifferences(
          [&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return ProjectOrDie(*c.camera, s.p_WI, q, s.y_W); },
          s.q_WI, kStep);
      const auto num_y = CentralDifferences(
          [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return ProjectOrDie(*c.camera, s.p_WI, s.q_WI, y); },
          s.y_W, kStep);
      const double e_p = RelativeError(proj->H_p, num_p);
      const double e_q = RelativeError(proj->H_q, num_q);
      const double e_y = RelativeError(proj->H_y, num_y);
      EXPECT_LT(e_p, kJacobianTolerance) << c.name << " trial " << trial;
      EXPECT_LT(e_q, kJacobianTolerance) << c.name << " trial " << trial;
      EXPECT_LT(e_y, kJacobianTolerance) << c.name << " trial " << trial;
      worst = std::max({worst, e_p, e_q, e_y});
    }
    std::cout << c.name << ": worst relative error of the point Jacobians " << worst << "\n";
  }
}

TEST(ImageMeasurement, FollowsThePapersProjection) {
  // Undistorted centre ray: a point straight ahead lands on (u0, v0); to the left (x^I > 0)
  // lands left of it (u < u0), above (y^I > 0) lands above it (v < v0).
  const auto camera = DavisonCamera();
  const Eigen::Vector4d identity(1, 0, 0, 0);
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const auto centre = ProjectWorldPoint(*camera, origin, identity, {0, 0, 2});
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->uv_px.x(), 162.0, 1e-12);
  EXPECT_NEAR(centre->uv_px.y(), 125.0, 1e-12);
  const auto left_up = ProjectWorldPoint(*camera, origin, identity, {0.2, 0.1, 2});
  ASSERT_TRUE(left_up.has_value());
  EXPECT_LT(left_up->uv_px.x(), 162.0);
  EXPECT_LT(left_up->uv_px.y(), 125.0);
  EXPECT_FALSE(ProjectWorldPoint(*camera, origin, identity, {0, 0, -1}).has_value());
}

// ---- Image: ray features -------------------------------------------------------------------

TEST(ImageMeasurement, RayJacobiansMatchCentralDifferences) {
  for (const NamedCamera& c : Cameras()) {
    std::mt19937 rng(23);
    double worst = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const Scene s = RandomScene(*c.camera, &rng);
      // The ray from a point behind the feature's line through y_W, at depth λ.
      std::uniform_real_distribution<double> depth(kMinDepth_m, kMaxDepth_m);
      const double lambda = depth(rng);
      const Eigen::Vector3d h = (s.y_W - s.p_WI + 0.1 * UniformVector(&rng, 1.0)).normalized();
      const RayFeature::Vector ray = RayFeature::Make(s.y_W - lambda * h, h);

      InterfaceState x;
      x.p_WI_m = s.p_WI;
      x.q_WI = core::QuatFromWxyz(s.q_WI);
      EkfState state(x, InterfaceMatrix::Identity() * 1e-4);
      const auto feature = state.AddRayFeature(ray, {}, 1e-4 * Eigen::Matrix<double, 6, 6>::Identity());
      const auto pred = PredictRayFeature(state, *c.camera, *feature, lambda, kSigmaPixel_px);
      ASSERT_TRUE(pred.has_value()) << c.name << " trial " << trial;
      const Eigen::Vector4d q = state.Value(state.q_WI());
      const RayFeature::Vector ray_state = state.Value(*feature);
      const auto num_ray = CentralDifferences(
          [&](const Eigen::VectorXd& r) -> Eigen::VectorXd {
            return ProjectOrDie(*c.camera, s.p_WI, q, RayFeature::PointAtDepth(r, lambda));
          },
          ray_state, kStep);
      ASSERT_EQ(pred->H.size(), 3u);
      EXPECT_EQ(pred->H[2].variable, feature.get());
      const double e = RelativeError(pred->H[2].J, num_ray);
      EXPECT_LT(e, kJacobianTolerance) << c.name << " trial " << trial;
      worst = std::max(worst, e);
      // Pose blocks equal the point model's at y = r + λh.
      const auto proj = ProjectWorldPoint(*c.camera, s.p_WI, q, RayFeature::PointAtDepth(ray_state, lambda));
      ASSERT_TRUE(proj.has_value());
      EXPECT_EQ(pred->H[0].J, Eigen::MatrixXd(proj->H_p));
      EXPECT_EQ(pred->H[1].J, Eigen::MatrixXd(proj->H_q));
    }
    std::cout << c.name << ": worst relative error of the ray Jacobian " << worst << "\n";
  }
}

// ---- Innovation covariance -----------------------------------------------------------------

TEST(ImageMeasurement, SparseInnovationCovarianceEqualsDense) {
  const auto camera = DavisonCamera();
  std::mt19937 rng(31);
  InterfaceState x;
  x.q_WI = core::QuatFromRotationVector(Eigen::Vector3d(0.05, -0.1, 0.02));
  InterfaceSigmas sigmas;
  sigmas.position_m = 0.05;
  sigmas.orientation_rad = 0.03;
  sigmas.velocity_mps = 0.1;
  EkfState state(x, InterfaceCovariance(x.q_WI, sigmas));
  std::vector<std::shared_ptr<PointFeature>> points;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d y_I = (1.0 + i * 0.5) * camera->Unproject(RandomPixel(*camera, &rng));
    points.push_back(state.AddPointFeature(
        state.interface_state().q_WI * y_I,
        {{&state.p_WI(), Eigen::MatrixXd::Identity(3, 3)}, {&state.q_WI(), Eigen::MatrixXd::Random(3, 4)}},
        0.01 * Eigen::Matrix3d::Identity()));
  }
  const auto ray = AddRayFromPixel(*camera, {100.0, 80.0}, kSigmaPixel_px, &state);
  ASSERT_NE(ray, nullptr);
  for (const auto& point : points) {
    const auto pred = PredictPointFeature(state, *camera, *point, kSigmaPixel_px);
    ASSERT_TRUE(pred.has_value());
    MeasurementStack stack;
    AppendImageMeasurement(*pred, pred->uv_px, &stack);
    const Eigen::MatrixXd H = stack.DenseJacobian(state.dim());
    const Eigen::MatrixXd S_dense = H * state.P() * H.transpose() + pred->R_px2;
    EXPECT_LT((pred->S_px2 - S_dense).norm(), 1e-12 * S_dense.norm());
    EXPECT_EQ(pred->S_px2, pred->S_px2.transpose());
  }
  const auto pred = PredictRayFeature(state, *camera, *ray, 2.0, kSigmaPixel_px);
  ASSERT_TRUE(pred.has_value());
  MeasurementStack stack;
  AppendImageMeasurement(*pred, pred->uv_px, &stack);
  const Eigen::MatrixXd H = stack.DenseJacobian(state.dim());
  const Eigen::MatrixXd S_dense = H * state.P() * H.transpose() + pred->R_px2;
  EXPECT_LT((pred->S_px2 - S_dense).norm(), 1e-12 * S_dense.norm());
  // Seen again from the pose it was initialized at, the ray projects (at any depth) back onto
  // the pixel it came from.
  EXPECT_LT((pred->uv_px - Eigen::Vector2d(100.0, 80.0)).norm(), 1e-6);
}

// ---- Ray initialization -------------------------------------------------------------------

TEST(FeatureInitialization, RayFromPixelJacobiansMatchCentralDifferences) {
  for (const NamedCamera& c : Cameras()) {
    std::mt19937 rng(41);
    double worst = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const Scene s = RandomScene(*c.camera, &rng);
      const auto init = RayFromPixel(*c.camera, s.p_WI, s.q_WI, s.uv_px);
      ASSERT_TRUE(init.has_value());
      // The ray passes through the scene point, with a unit direction.
      const Eigen::Vector3d h = RayFeature::Direction(init->ray_W);
      EXPECT_NEAR(h.norm(), 1.0, 1e-14);
      const Eigen::Vector3d to_point = s.y_W - s.p_WI;
      EXPECT_LT((to_point - to_point.dot(h) * h).norm(), 1e-9) << c.name;
      const auto ray_of = [&](const Eigen::Vector3d& p, const Eigen::Vector4d& q,
                              const Eigen::Vector2d& uv) -> Eigen::VectorXd {
        return RayFromPixel(*c.camera, p, q, uv).value().ray_W;
      };
      const auto num_p = CentralDifferences(
          [&](const Eigen::VectorXd& p) { return ray_of(p, s.q_WI, s.uv_px); }, s.p_WI, kStep);
      const auto num_q = CentralDifferences(
          [&](const Eigen::VectorXd& q) { return ray_of(s.p_WI, q, s.uv_px); }, s.q_WI, kStep);
      const auto num_uv = CentralDifferences(
          [&](const Eigen::VectorXd& uv) { return ray_of(s.p_WI, s.q_WI, uv); }, s.uv_px,
          kPixelStep_px);
      const double e_p = RelativeError(init->J_p, num_p);
      const double e_q = RelativeError(init->J_q, num_q);
      const double e_uv = RelativeError(init->J_uv, num_uv);
      EXPECT_LT(e_p, kJacobianTolerance) << c.name << " trial " << trial;
      EXPECT_LT(e_q, kJacobianTolerance) << c.name << " trial " << trial;
      EXPECT_LT(e_uv, kJacobianTolerance) << c.name << " trial " << trial;
      worst = std::max({worst, e_p, e_q, e_uv});
    }
    std::cout << c.name << ": worst relative error of the ray-initialization Jacobians " << worst
              << "\n";
  }
}

// ---- Orientation ----------------------------------------------------------------------------

TEST(OrientationMeasurement, IsTheStateQuaternionWithIdentityJacobian) {
  std::mt19937 rng(3);
  const Eigen::Vector4d q = core::QuatToWxyz(core::QuatFromRotationVector(UniformVector(&rng, 2.0)));
  Eigen::Matrix4d H;
  EXPECT_EQ(PredictOrientation(q, &H), q);
  const auto num = CentralDifferences(
      [](const Eigen::VectorXd& qi) -> Eigen::VectorXd { return PredictOrientation(qi); }, q, kStep);
  EXPECT_LT(RelativeError(H, num), kJacobianTolerance);
}

TEST(OrientationMeasurement, FlipsToTheStatesHemisphere) {
  const Eigen::Vector4d q_state = core::QuatToWxyz(core::QuatFromRotationVector({0.1, 0.2, 0.3}));
  const Eigen::Vector4d near = core::QuatToWxyz(core::QuatFromRotationVector({0.11, 0.2, 0.3}));
  EXPECT_EQ(FlipToHemisphere(near, q_state), near);
  EXPECT_EQ(FlipToHemisphere(-near, q_state), near);
  EXPECT_EQ(FlipToHemisphere(FlipToHemisphere(-near, q_state), q_state), near);  // idempotent
  // A rotation by nearly 2π is the state's rotation seen from the other hemisphere.
  InterfaceState x;
  x.q_WI = core::QuatFromWxyz(q_state);
  EkfState state(x, InterfaceMatrix::Identity() * 1e-4);
  MeasurementStack stack;
  AppendOrientationMeasurement(state, core::QuatFromWxyz(-near), 3e-3, &stack);
  EXPECT_LT(stack.Innovation().norm(), 0.01);
  EXPECT_EQ(stack.NoiseCovariance(), 9e-6 * Eigen::MatrixXd::Identity(4, 4));
}

TEST(OrientationMeasurement, SensorAlignmentRoundTrips) {
  // At bootstrap q^WO is fixed so that the sensor reproduces the vision pose; afterwards a
  // rotation of the interface by δ (in W) shows up as the same rotation of the measurement.
  const Eigen::Quaterniond q_WI = core::QuatFromRotationVector({0.1, 0.5, -0.2});
  const Eigen::Quaterniond q_IS = core::QuatFromRotationVector({0.0, 0.0, M_PI / 2});
  const Eigen::Quaterniond q_OS = core::QuatFromRotationVector({1.0, -0.3, 0.4});
  const Eigen::Quaterniond q_WO = AlignSensorReference(q_WI, q_IS, q_OS);
  EXPECT_TRUE(OrientationFromSensor(q_WO, q_OS, q_IS).isApprox(q_WI, 1e-14));
  const Eigen::Quaterniond delta_W = core::QuatFromRotationVector({0.0, 0.3, 0.0});
  const Eigen::Quaterniond q_WI_later = delta_W * q_WI;
  // The sensor's frame moved with the interface: q^OS' = q^OW q^WI' q^IS.
  const Eigen::Quaterniond q_OS_later = q_WO.conjugate() * q_WI_later * q_IS;
  EXPECT_TRUE(OrientationFromSensor(q_WO, q_OS_later, q_IS).isApprox(q_WI_later, 1e-14));
}

// ---- Acceleration --------------------------------------------------------------------------

TEST(AccelerationMeasurement, IsAccelerationPlusBiasWithIdentityJacobians) {
  const Eigen::Vector3d a(0.1, -0.2, 0.3), b(0.01, 0.02, -0.03);
  Eigen::Matrix3d H_a, H_b;
  EXPECT_EQ(PredictAcceleration(a, b, &H_a, &H_b), a + b);
  Eigen::VectorXd ab(6);
  ab << a, b;
  const auto num = CentralDifferences(
      [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
        return PredictAcceleration(v.head<3>(), v.tail<3>());
      },
      ab, kStep);
  Eigen::MatrixXd H(3, 6);
  H << H_a, H_b;
  EXPECT_LT(RelativeError(H, num), kJacobianTolerance);
}

TEST(AccelerationMeasurement, WorldFrameMeasurementRemovesGravity) {
  constexpr double kGravity = 9.81;
  EXPECT_EQ(GravityInWorld(kGravity), Eigen::Vector3d(0.0, -kGravity, 0.0));  // W has y up
  const Eigen::Quaterniond q_WO = core::QuatFromRotationVector({0.0, 0.7, 0.0});
  const Eigen::Quaterniond q_OS = core::QuatFromRotationVector({0.3, -0.2, 1.1});
  const Eigen::Matrix3d R_SW = (q_WO * q_OS).conjugate().toRotationMatrix();
  // At rest the accelerometer feels +g up: f^S = R^SW (0, g, 0); the measurement is zero.
  const Eigen::Vector3d f_rest_S = R_SW * Eigen::Vector3d(0.0, kGravity, 0.0);
  EXPECT_LT(WorldAccelFromSpecificForce(q_WO, q_OS, f_rest_S, kGravity).norm(), 1e-14);
  // Accelerating by a^W: f^S = R^SW (a^W − g^W).
  const Eigen::Vector3d a_W(0.5, -1.0, 2.0);
  const Eigen::Vector3d f_S = R_SW * (a_W - GravityInWorld(kGravity));
  EXPECT_TRUE(WorldAccelFromSpecificForce(q_WO, q_OS, f_S, kGravity).isApprox(a_W, 1e-14));
}

// ---- The sensor alignment correction δθ (R^WO = R(δθ) R̂^WO) ---------------------------------

TEST(OrientationMeasurement, AlignedJacobiansMatchCentralDifferences) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector4d q = core::QuatToWxyz(core::QuatFromRotationVector(UniformVector(&rng, 2.0)));
    const Eigen::Vector3d dtheta = UniformVector(&rng, 0.05);
    Eigen::Matrix4d H_q;
    Eigen::Matrix<double, 4, 3> H_dtheta;
    PredictAlignedOrientation(q, dtheta, &H_q, &H_dtheta);
    Eigen::VectorXd x(7);
    x << q, dtheta;
    const auto num = CentralDifferences(
        [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
          return PredictAlignedOrientation(v.head<4>(), v.tail<3>());
        },
        x, kStep);
    Eigen::MatrixXd H(4, 7);
    H << H_q, H_dtheta;
    EXPECT_LT(RelativeError(H, num), kJacobianTolerance) << "trial " << trial;
  }
}

TEST(OrientationMeasurement, AlignmentCorrectionExplainsAMisalignedReference) {
  // The true reference is R(δθ) R̂^WO; a sensor reading formed with the true one and measured
  // with R̂^WO is predicted exactly by h(q^WI, δθ), and at δθ = 0 h is the paper's q^WI.
  const Eigen::Quaterniond q_WI = core::QuatFromRotationVector({0.2, -0.4, 0.1});
  const Eigen::Quaterniond q_IS = core::QuatFromRotationVector({0.0, 0.1, 0.0});
  const Eigen::Quaterniond q_WO_hat = core::QuatFromRotationVector({0.0, 0.5, 0.0});
  const Eigen::Vector3d dtheta(0.004, -0.012, 0.003);
  const Eigen::Quaterniond q_WO_true = core::QuatFromRotationVector(dtheta) * q_WO_hat;
  const Eigen::Quaterniond q_OS = q_WO_true.conjugate() * q_WI * q_IS;  // what the sensor reads
  const Eigen::Vector4d z = core::QuatToWxyz(OrientationFromSensor(q_WO_hat, q_OS, q_IS));
  const Eigen::Vector4d h = PredictAlignedOrientation(core::QuatToWxyz(q_WI), dtheta);
  EXPECT_LT((FlipToHemisphere(z, h) - h).norm(), 1e-14);
  EXPECT_EQ(PredictAlignedOrientation(core::QuatToWxyz(q_WI), Eigen::Vector3d::Zero()),
            PredictOrientation(core::QuatToWxyz(q_WI)));
}

TEST(AccelerationMeasurement, AlignedJacobiansMatchCentralDifferences) {
  constexpr double kGravity = 9.81;
  std::mt19937 rng(12);
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::VectorXd x(9);
    x << UniformVector(&rng, 20.0), UniformVector(&rng, 0.2), UniformVector(&rng, 0.05);
    Eigen::Matrix3d H_a, H_b, H_dtheta;
    PredictAlignedAcceleration(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), kGravity, &H_a,
                               &H_b, &H_dtheta);
    const auto num = CentralDifferences(
        [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
          return PredictAlignedAcceleration(v.segment<3>(0), v.segment<3>(3), v.segment<3>(6), kGravity);
        },
        x, kStep);
    Eigen::MatrixXd H(3, 9);
    H << H_a, H_b, H_dtheta;
    EXPECT_LT(RelativeError(H, num), kJacobianTolerance) << "trial " << trial;
  }
}

TEST(AccelerationMeasurement, AlignmentCorrectionExplainsAMisalignedReference) {
  constexpr double kGravity = 9.81;
  const Eigen::Quaterniond q_WO_hat = core::QuatFromRotationVector({0.0, 0.7, 0.0});
  const Eigen::Vector3d dtheta(-0.01, 0.02, 0.005);
  const Eigen::Quaterniond q_WO_true = core::QuatFromRotationVector(dtheta) * q_WO_hat;
  const Eigen::Quaterniond q_OS = core::QuatFromRotationVector({0.3, -0.2, 1.1});
  const Eigen::Vector3d a_W(0.5, -1.0, 2.0), b_W(0.02, -0.01, 0.03);
  // The sensor feels the true specific force (bias included, as the model's h = a + b has it).
  const Eigen::Vector3d f_S =
      (q_WO_true * q_OS).conjugate() * (a_W + b_W - GravityInWorld(kGravity));
  const Eigen::Vector3d z = WorldAccelFromSpecificForce(q_WO_hat, q_OS, f_S, kGravity);
  EXPECT_LT((PredictAlignedAcceleration(a_W, b_W, dtheta, kGravity) - z).norm(), 1e-12);
  EXPECT_LT((PredictAlignedAcceleration(a_W, b_W, Eigen::Vector3d::Zero(), kGravity) -
             PredictAcceleration(a_W, b_W)).norm(), 1e-12);
}

// ---- Gyroscope -----------------------------------------------------------------------------

TEST(GyroMeasurement, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::VectorXd x(7);
    x << core::QuatToWxyz(core::QuatFromRotationVector(UniformVector(&rng, 2.0))), UniformVector(&rng, 9.0);
    Eigen::Matrix<double, 3, 4> H_q;
    Eigen::Matrix3d H_w;
    PredictInterfaceRate(x.head<4>(), x.tail<3>(), &H_q, &H_w);
    const auto num = CentralDifferences(
        [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
          return PredictInterfaceRate(v.head<4>(), v.tail<3>());
        },
        x, kStep);
    Eigen::MatrixXd H(3, 7);
    H << H_q, H_w;
    EXPECT_LT(RelativeError(H, num), kJacobianTolerance) << "trial " << trial;
  }
}

TEST(GyroMeasurement, PredictsTheRateTheMountedGyroReads) {
  // ω^W of the interface, seen by a gyro mounted with R^IS: ω^S = R^SI R^IW ω^W.
  const Eigen::Quaterniond q_WI = core::QuatFromRotationVector({0.3, 1.0, -0.2});
  const Eigen::Quaterniond q_IS = core::QuatFromRotationVector({0.0, 0.0, M_PI / 2});
  const Eigen::Vector3d w_W(1.0, -9.0, 0.5);
  const Eigen::Vector3d w_S = (q_WI * q_IS).conjugate() * w_W;
  EXPECT_LT((InterfaceRateFromGyro(q_IS, w_S) - PredictInterfaceRate(core::QuatToWxyz(q_WI), w_W)).norm(),
            1e-12);
}

}  // namespace
}  // namespace mimic::backend
