// Camera models against truth: cv::projectPoints (values and its Jacobian), the published
// formulas evaluated independently, central differences, and round trips over whole images.

#include "core/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <random>
#include <sstream>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "tests/test_data.h"
#include "tests/test_calibrations.h"

namespace mimic::core {
namespace {

using test::DavisonCalibration;
using test::EurocCalibration;

// EuRoC V1 cam0 (mav0/cam0/sensor.yaml).
constexpr int kEurocWidth = 752;
constexpr int kEurocHeight = 480;
constexpr double kEurocFu = 458.654, kEurocFv = 457.296, kEurocCu = 367.215, kEurocCv = 248.375;
const Eigen::Vector4d kEurocDistortion(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05);

// Davison's test sequence camera (SceneLib "Unibrain wide").
constexpr int kDavisonWidth = 320;
constexpr int kDavisonHeight = 240;
constexpr double kDavisonU0 = 162.0, kDavisonV0 = 125.0, kDavisonF = 195.0, kDavisonKd1 = 9e-6;

// Accepted round-trip error (px) and relative Jacobian error.
constexpr double kRoundTripTolerance_px = 1e-6;
constexpr double kJacobianTolerance = 1e-6;

PinholeRadTanCamera EurocCamera() {
  return PinholeRadTanCamera(kEurocWidth, kEurocHeight, kEurocFu, kEurocFv, kEurocCu, kEurocCv,
                             kEurocDistortion);
}

DavisonRadialCamera DavisonCamera() {
  return DavisonRadialCamera(kDavisonWidth, kDavisonHeight, kDavisonF, kDavisonF, kDavisonU0,
                             kDavisonV0, kDavisonKd1);
}

// Pixels on a grid over the whole image, the border rows and columns included, plus the
// outer edges of the border pixels (−0.5 and size − 0.5).
std::vector<Eigen::Vector2d> ImageGrid(const CameraModel& camera, double step_px) {
  std::vector<double> us, vs;
  for (double u = 0.0; u < camera.width_px() - 1; u += step_px) us.push_back(u);
  for (double v = 0.0; v < camera.height_px() - 1; v += step_px) vs.push_back(v);
  us.insert(us.end(), {camera.width_px() - 1.0, -0.5, camera.width_px() - 0.5});
  vs.insert(vs.end(), {camera.height_px() - 1.0, -0.5, camera.height_px() - 0.5});
  std::vector<Eigen::Vector2d> grid;
  for (double u : us) {
    for (double v : vs) grid.emplace_back(u, v);
  }
  return grid;
}

// Points in front of the camera whose images cover the whole image: rays through the grid
// pixels at several depths.
std::vector<Eigen::Vector3d> PointsOverImage(const CameraModel& camera, double step_px) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector2d& uv : ImageGrid(camera, step_px)) {
    for (double depth : {0.3, 1.0, 4.0, 25.0}) points.push_back(depth * camera.Unproject(uv));
  }
  return points;
}

void ExpectRoundTripOverImage(const CameraModel& camera) {
  double worst_px = 0.0;
  for (const Eigen::Vector2d& uv : ImageGrid(camera, 4.0)) {
    const Eigen::Vector3d ray = camera.Unproject(uv);
    EXPECT_EQ(ray.z(), 1.0);
    Eigen::Vector2d back;
    ASSERT_TRUE(camera.Project(ray, &back)) << "pixel " << uv.transpose();
    const double error = (back - uv).norm();
    worst_px = std::max(worst_px, error);
    EXPECT_LT(error, kRoundTripTolerance_px) << "pixel " << uv.transpose();
    // And the other way: a point on the ray, at another depth, projects to the same pixel.
    ASSERT_TRUE(camera.Project(3.7 * ray, &back));
    EXPECT_LT((back - uv).norm(), kRoundTripTolerance_px) << "pixel " << uv.transpose();
  }
  std::ostringstream worst;
  worst << std::scientific << worst_px;
  ::testing::Test::RecordProperty("worst_round_trip_px", worst.str());
}

// Central differences of Project, step relative to the point's distance.
Eigen::Matrix<double, 2, 3> NumericProjectJacobian(const CameraModel& camera,
                                                   const Eigen::Vector3d& y) {
  constexpr double kRelativeStep = 1e-5;
  const double h = kRelativeStep * y.norm();
  Eigen::Matrix<double, 2, 3> J;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d yp = y, ym = y;
    yp[i] += h;
    ym[i] -= h;
    Eigen::Vector2d up, um;
    EXPECT_TRUE(camera.Project(yp, &up));
    EXPECT_TRUE(camera.Project(ym, &um));
    J.col(i) = (up - um) / (2.0 * h);
  }
  return J;
}

void ExpectJacobianMatchesNumeric(const CameraModel& camera, const Eigen::Vector3d& y) {
  Eigen::Vector2d uv, uv_without_jacobian;
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(camera.Project(y, &uv, &J)) << y.transpose();
  ASSERT_TRUE(camera.Project(y, &uv_without_jacobian));
  EXPECT_EQ(uv, uv_without_jacobian);
  const Eigen::Matrix<double, 2, 3> numeric = NumericProjectJacobian(camera, y);
  EXPECT_LT((J - numeric).norm() / numeric.norm(), kJacobianTolerance)
      << "point " << y.transpose() << " pixel " << uv.transpose() << "\nanalytic\n" << J
      << "\nnumeric\n" << numeric;
}

void ExpectJacobianOverImage(const CameraModel& camera) {
  // The grid reaches the corners; add off-axis random points too.
  for (const Eigen::Vector3d& y : PointsOverImage(camera, 37.0)) ExpectJacobianMatchesNumeric(camera, y);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> lateral(-0.8, 0.8), depth(0.2, 10.0);
  for (int i = 0; i < 200; ++i) {
    const double z = depth(rng);
    ExpectJacobianMatchesNumeric(camera, Eigen::Vector3d(lateral(rng) * z, lateral(rng) * z, z));
  }
}

// ---- Round trips ----------------------------------------------------------------------------

TEST(PinholeRadTanCamera, RoundTripOverWholeEurocImage) { ExpectRoundTripOverImage(EurocCamera()); }

TEST(DavisonRadialCamera, RoundTripOverWholeDavisonImage) { ExpectRoundTripOverImage(DavisonCamera()); }

// ---- Jacobians ------------------------------------------------------------------------------

TEST(PinholeRadTanCamera, JacobianMatchesCentralDifferences) { ExpectJacobianOverImage(EurocCamera()); }

TEST(DavisonRadialCamera, JacobianMatchesCentralDifferences) {
  ExpectJacobianOverImage(DavisonCamera());
}

// ---- Conventions and formulas ---------------------------------------------------------------

TEST(PinholeRadTanCamera, LeftProjectsLeftAndUpProjectsUp) {
  const PinholeRadTanCamera camera = EurocCamera();
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(0.2, 0.0, 1.0), &uv));  // to the left
  EXPECT_LT(uv.x(), kEurocCu);
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(0.0, 0.2, 1.0), &uv));  // up
  EXPECT_LT(uv.y(), kEurocCv);
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(-0.2, -0.2, 1.0), &uv));  // right and down
  EXPECT_GT(uv.x(), kEurocCu);
  EXPECT_GT(uv.y(), kEurocCv);
}

TEST(DavisonRadialCamera, LeftProjectsLeftAndUpProjectsUp) {
  const DavisonRadialCamera camera = DavisonCamera();
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(0.2, 0.0, 1.0), &uv));
  EXPECT_LT(uv.x(), kDavisonU0);
  EXPECT_DOUBLE_EQ(uv.y(), kDavisonV0);
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(0.0, 0.2, 1.0), &uv));
  EXPECT_LT(uv.y(), kDavisonV0);
  EXPECT_DOUBLE_EQ(uv.x(), kDavisonU0);
}

TEST(PinholeRadTanCamera, WithoutDistortionIsThePapersPinhole) {
  // u = u0 − f·ku·x/z, v = v0 − f·kv·y/z.
  CameraCalibration c = EurocCalibration();
  c.distortion = DistortionModel::kNone;
  c.radtan.setZero();
  const auto camera = MakeCamera(c);
  const Eigen::Vector3d y(0.31, -0.17, 1.9);
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera->Project(y, &uv));
  EXPECT_NEAR(uv.x(), kEurocCu - kEurocFu * y.x() / y.z(), 1e-12);
  EXPECT_NEAR(uv.y(), kEurocCv - kEurocFv * y.y() / y.z(), 1e-12);
}

TEST(DavisonRadialCamera, MatchesSceneLibFormula) {
  // Evaluated here step by step from the data README's description.
  const DavisonRadialCamera camera = DavisonCamera();
  const Eigen::Vector3d y(-0.5, 0.25, 1.0);
  const double uu = kDavisonU0 - kDavisonF * y.x() / y.z();  // 259.5
  const double vu = kDavisonV0 - kDavisonF * y.y() / y.z();  // 76.25
  const double ru = std::hypot(uu - kDavisonU0, vu - kDavisonV0);
  const double rd = ru / std::sqrt(1.0 + 2.0 * kDavisonKd1 * ru * ru);
  const double ud = kDavisonU0 + (uu - kDavisonU0) * rd / ru;
  const double vd = kDavisonV0 + (vu - kDavisonV0) * rd / ru;
  Eigen::Vector2d uv;
  ASSERT_TRUE(camera.Project(y, &uv));
  EXPECT_NEAR(uv.x(), ud, 1e-12);
  EXPECT_NEAR(uv.y(), vd, 1e-12);
  // Barrel distortion pulls the pixel toward the centre.
  EXPECT_LT(std::hypot(uv.x() - kDavisonU0, uv.y() - kDavisonV0), ru);
  // And back with r_u = r_d / sqrt(1 − 2·kd1·r_d²).
  const double ru_back = rd / std::sqrt(1.0 - 2.0 * kDavisonKd1 * rd * rd);
  EXPECT_NEAR(ru_back, ru, 1e-10);
  const Eigen::Vector3d ray = camera.Unproject(uv);
  EXPECT_NEAR(ray.x(), y.x(), 1e-12);
  EXPECT_NEAR(ray.y(), y.y(), 1e-12);
}

// ---- OpenCV cross-check ---------------------------------------------------------------------

TEST(PinholeRadTanCamera, MatchesCvProjectPointsAndItsJacobian) {
  const PinholeRadTanCamera camera = EurocCamera();
  std::vector<Eigen::Vector3d> points_I = PointsOverImage(camera, 23.0);
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> lateral(-1.0, 1.0), depth(0.1, 20.0);
  for (int i = 0; i < 500; ++i) {
    const double z = depth(rng);
    points_I.emplace_back(lateral(rng) * z, lateral(rng) * z, z);
  }
  // To OpenCV's optical frame: x_C = −x_I, y_C = −y_I, z_C = z_I.
  std::vector<cv::Point3d> points_C;
  for (const Eigen::Vector3d& y : points_I) points_C.emplace_back(-y.x(), -y.y(), y.z());
  const cv::Matx33d K(kEurocFu, 0.0, kEurocCu, 0.0, kEurocFv, kEurocCv, 0.0, 0.0, 1.0);
  const cv::Vec4d dist(kEurocDistortion[0], kEurocDistortion[1], kEurocDistortion[2],
                       kEurocDistortion[3]);
  const cv::Vec3d rvec(0.0, 0.0, 0.0), tvec(0.0, 0.0, 0.0);
  std::vector<cv::Point2d> pixels;
  cv::Mat jacobian;  // 2N x (3 rvec + 3 tvec + 2 f + 2 c + 4 dist)
  cv::projectPoints(points_C, rvec, tvec, K, dist, pixels, jacobian);
  ASSERT_EQ(pixels.size(), points_I.size());
  constexpr int kTvecColumn = 3;  // with R = I and t = 0, d/dt is d/d(y_C)
  for (size_t i = 0; i < points_I.size(); ++i) {
    Eigen::Vector2d uv;
    Eigen::Matrix<double, 2, 3> J_I;
    ASSERT_TRUE(camera.Project(points_I[i], &uv, &J_I)) << points_I[i].transpose();
    EXPECT_NEAR(uv.x(), pixels[i].x, 1e-9) << points_I[i].transpose();
    EXPECT_NEAR(uv.y(), pixels[i].y, 1e-9) << points_I[i].transpose();
    // d uv/d y_C = d uv/d y_I · d y_I/d y_C = J_I · diag(−1, −1, 1).
    const Eigen::Matrix<double, 2, 3> J_C = J_I * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
    Eigen::Matrix<double, 2, 3> J_cv;
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 3; ++k) {
        J_cv(r, k) = jacobian.at<double>(static_cast<int>(2 * i) + r, kTvecColumn + k);
      }
    }
    EXPECT_LT((J_C - J_cv).norm() / J_cv.norm(), 1e-9) << points_I[i].transpose();
  }
}

// ---- Rejections -----------------------------------------------------------------------------

void ExpectRejectsPointsNotInFront(const CameraModel& camera) {
  const Eigen::Vector2d sentinel(-123.0, -456.0);
  for (const Eigen::Vector3d& y :
       {Eigen::Vector3d(0.1, 0.1, -1.0), Eigen::Vector3d(0.0, 0.0, -1e-3), Eigen::Vector3d(0.0, 0.0, 0.0),
        Eigen::Vector3d(1.0, 1.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.5 * CameraModel::kMinDepth),
        Eigen::Vector3d(0.0, 0.0, CameraModel::kMinDepth),
        Eigen::Vector3d(std::nan(""), 0.0, 1.0), Eigen::Vector3d(0.0, 0.0, INFINITY),
        Eigen::Vector3d(1e300, -1e300, 1.0), Eigen::Vector3d(1e160, 0.0, 1.0)}) {
    Eigen::Vector2d uv = sentinel;
    Eigen::Matrix<double, 2, 3> J = Eigen::Matrix<double, 2, 3>::Constant(7.0);
    EXPECT_FALSE(camera.Project(y, &uv, &J)) << y.transpose();
    EXPECT_EQ(uv, sentinel) << "outputs must be untouched";
    EXPECT_EQ(J, (Eigen::Matrix<double, 2, 3>::Constant(7.0)));
  }
  // Just in front is fine, and finite.
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> J;
  ASSERT_TRUE(camera.Project(Eigen::Vector3d(0.0, 0.0, 2.0 * CameraModel::kMinDepth), &uv, &J));
  EXPECT_TRUE(uv.allFinite());
  EXPECT_TRUE(J.allFinite());
}

TEST(PinholeRadTanCamera, RejectsPointsNotInFront) { ExpectRejectsPointsNotInFront(EurocCamera()); }

TEST(DavisonRadialCamera, RejectsPointsNotInFront) { ExpectRejectsPointsNotInFront(DavisonCamera()); }

TEST(PinholeRadTanCamera, EurocRadialDistortionNeverTurnsBack) {
  EXPECT_TRUE(std::isinf(EurocCamera().max_normalized_radius2()));
  // So far-off-axis points still project (far outside the image).
  Eigen::Vector2d uv;
  ASSERT_TRUE(EurocCamera().Project(Eigen::Vector3d(30.0, 0.0, 1.0), &uv));
  EXPECT_LT(uv.x(), -1000.0);
}

TEST(PinholeRadTanCamera, RejectsPointsBeyondTheRadialFold) {
  // k1 = −0.5, k2 = 0: d/dr [r (1 − r²/2)] = 1 − 1.5 r² vanishes at r² = 2/3; beyond it a
  // point would fold back toward the centre.
  const PinholeRadTanCamera camera(640, 480, 400.0, 400.0, 320.0, 240.0,
                                   Eigen::Vector4d(-0.5, 0.0, 0.0, 0.0));
  EXPECT_NEAR(camera.max_normalized_radius2(), 2.0 / 3.0, 1e-15);
  Eigen::Vector2d uv;
  EXPECT_TRUE(camera.Project(Eigen::Vector3d(0.8, 0.0, 1.0), &uv));   // r² = 0.64
  EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.9, 0.0, 1.0), &uv));  // r² = 0.81
  EXPECT_FALSE(camera.Project(Eigen::Vector3d(0.0, 1.4, 1.0), &uv));  // would land at r = 0.028
  // With k2 > 0 and a real fold: 1 − 3·0.5 s + 5·0.1 s² = 0 at s = 1 and s = 2.
  const PinholeRadTanCamera quartic(640, 480, 400.0, 400.0, 320.0, 240.0,
                                    Eigen::Vector4d(-0.5, 0.1, 0.0, 0.0));
  EXPECT_NEAR(quartic.max_normalized_radius2(), 1.0, 1e-15);
}

// ---- IsInImage ------------------------------------------------------------------------------

TEST(CameraModel, IsInImage) {
  const DavisonRadialCamera camera = DavisonCamera();
  EXPECT_EQ(camera.width_px(), kDavisonWidth);
  EXPECT_EQ(camera.height_px(), kDavisonHeight);
  EXPECT_TRUE(camera.IsInImage(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_TRUE(camera.IsInImage(Eigen::Vector2d(319.0, 239.0)));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(319.5, 100.0)));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(100.0, -0.1)));
  EXPECT_TRUE(camera.IsInImage(Eigen::Vector2d(5.0, 234.0), 5.0));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(4.9, 100.0), 5.0));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(100.0, 234.1), 5.0));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(std::nan(""), 100.0)));
  EXPECT_FALSE(camera.IsInImage(Eigen::Vector2d(100.0, std::nan(""))));
}

// ---- MakeCamera -----------------------------------------------------------------------------

void ExpectSameProjection(const CameraModel& a, const CameraModel& b) {
  for (const Eigen::Vector3d& y : PointsOverImage(a, 41.0)) {
    Eigen::Vector2d ua, ub;
    ASSERT_TRUE(a.Project(y, &ua));
    ASSERT_TRUE(b.Project(y, &ub));
    EXPECT_LT((ua - ub).norm(), 1e-12);
  }
}

TEST(MakeCamera, BuildsTheModelTheCalibrationNames) {
  const auto euroc = MakeCamera(EurocCalibration());
  ASSERT_NE(dynamic_cast<const PinholeRadTanCamera*>(euroc.get()), nullptr);
  EXPECT_EQ(euroc->width_px(), kEurocWidth);
  EXPECT_EQ(euroc->height_px(), kEurocHeight);
  ExpectSameProjection(*euroc, EurocCamera());

  const auto davison = MakeCamera(DavisonCalibration());
  ASSERT_NE(dynamic_cast<const DavisonRadialCamera*>(davison.get()), nullptr);
  EXPECT_EQ(davison->width_px(), kDavisonWidth);
  ExpectSameProjection(*davison, DavisonCamera());

  CameraCalibration none = EurocCalibration();
  none.distortion = DistortionModel::kNone;
  none.radtan = Eigen::Vector4d(0.5, 0.5, 0.5, 0.5);  // ignored: kNone means no distortion
  const auto pinhole = MakeCamera(none);
  ASSERT_NE(dynamic_cast<const PinholeRadTanCamera*>(pinhole.get()), nullptr);
  Eigen::Vector2d uv;
  ASSERT_TRUE(pinhole->Project(Eigen::Vector3d(-0.4, 0.3, 1.0), &uv));
  EXPECT_NEAR(uv.x(), kEurocCu + 0.4 * kEurocFu, 1e-12);
  EXPECT_NEAR(uv.y(), kEurocCv - 0.3 * kEurocFv, 1e-12);
}

TEST(MakeCamera, FromEurocSensorYaml) {
  MIMIC_REQUIRE_DATA();
  const ConfigFile file =
      ConfigFile::Open(mimic::test::DataPath("euroc_v1_01_micro/mav0/cam0/sensor.yaml"));
  const auto camera = MakeCamera(LoadCameraCalibration(file.Root()));
  EXPECT_EQ(camera->width_px(), kEurocWidth);
  EXPECT_EQ(camera->height_px(), kEurocHeight);
  ExpectSameProjection(*camera, EurocCamera());
}

TEST(MakeCamera, RejectsUnusableCalibrations) {
  {
    CameraCalibration c = EurocCalibration();
    c.width_px = 0;
    EXPECT_THROW(MakeCamera(c), Error);
  }
  {
    CameraCalibration c = EurocCalibration();
    c.fv_px = 0.0;
    EXPECT_THROW(MakeCamera(c), Error);
  }
  {
    CameraCalibration c = EurocCalibration();
    c.cu_px = std::nan("");
    EXPECT_THROW(MakeCamera(c), Error);
  }
  {
    CameraCalibration c = EurocCalibration();
    c.radtan[1] = INFINITY;
    EXPECT_THROW(MakeCamera(c), Error);
  }
  {
    // Folds at r² = 1/3 (r ≈ 0.58), well inside the image corners (r ≈ 0.97).
    CameraCalibration c = EurocCalibration();
    c.radtan = Eigen::Vector4d(-1.0, 0.0, 0.0, 0.0);
    EXPECT_THROW(MakeCamera(c), Error);
  }
  {
    CameraCalibration c = DavisonCalibration();
    c.kd1_per_px2 = -1e-6;
    EXPECT_THROW(MakeCamera(c), Error);
  }
  {
    // kd1 = 1e-4 limits distorted radii to 70.7 px; the image reaches 205 px.
    CameraCalibration c = DavisonCalibration();
    c.kd1_per_px2 = 1e-4;
    try {
      MakeCamera(c);
      ADD_FAILURE() << "expected core::Error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("kd1"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mimic::core
