// Patch warping (frontend/patch_warp.h) against geometry computed here independently: a
// closed form for a plane approached head on, the plane-induced mapping differentiated
// numerically, and rendered views of a textured plane.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "frontend/active_search.h"
#include "frontend/image_patch.h"
#include "frontend/nssd.h"
#include "frontend/patch_template.h"
#include "frontend/patch_warp.h"
#include "tests/frontend/plane_view.h"
#include "tests/test_calibrations.h"

namespace mimic::frontend {
namespace {

using test::kPatchPx;
using test::kRegionPx;
using test::LookAt;
using test::PixelOf;

// The current pixel's image in the detection view through the plane (n_W, through p_W_m),
// computed with Eigen's Hyperplane / ParametrizedLine, independent of patch_warp.cpp.
Eigen::Vector2d MapThroughPlane(const core::CameraModel& camera, const CameraPose& T_WI,
                                const CameraPose& T_WI0, const Eigen::Vector3d& p_W_m,
                                const Eigen::Vector3d& n_W, const Eigen::Vector2d& uv_px) {
  const Eigen::Vector3d X = test::SeenOnPlane(camera, T_WI, uv_px, n_W, p_W_m);
  Eigen::Vector2d uv0_px;
  EXPECT_TRUE(camera.Project(T_WI0.R_WI.transpose() * (X - T_WI0.p_WI_m), &uv0_px));
  return uv0_px;
}

PatchReference ReferenceAt(const cv::Mat& image, const Eigen::Vector2d& uv_px, const CameraPose& T_WI0) {
  return MakePatchReference(image, uv_px, kRegionPx, T_WI0);
}

TEST(PatchWarp, ApproachingAPlaneHeadOnScalesByTheDepthRatio) {
  // Pinhole without distortion, plane z = 2 m facing the camera at the origin; the camera
  // then moves 0.5 m toward it: the view is magnified by 2 / 1.5, so A = (1.5 / 2) I.
  const core::PinholeRadTanCamera camera(320, 240, 200.0, 200.0, 160.0, 120.0, Eigen::Vector4d::Zero());
  CameraPose T_WI0;
  CameraPose T_WI;
  T_WI.p_WI_m = Eigen::Vector3d(0.0, 0.0, 0.5);
  const Eigen::Vector3d p_W_m(0.1, -0.05, 2.0);
  PatchReference reference;
  reference.T_WI0 = T_WI0;
  const WarpProbe probe = MakeWarpProbe(camera, T_WI, PixelOf(camera, T_WI, p_W_m), WarpStepPx(kPatchPx));
  const auto A = WarpJacobian(reference, camera, p_W_m, -Eigen::Vector3d::UnitZ(), probe);
  ASSERT_TRUE(A.has_value());
  EXPECT_LT((*A - 0.75 * Eigen::Matrix2d::Identity()).norm(), 1e-9) << *A;
}

TEST(PatchWarp, JacobianMatchesThePlaneMappingDifferentiated) {
  // Davison's camera (radial distortion), an oblique plane, a view turned and moved sideways.
  const auto camera = mimic::test::DavisonCamera();
  const CameraPose T_WI0 = LookAt(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.3, -0.8, 1.5));
  const CameraPose T_WI = LookAt(Eigen::Vector3d(0.4, 0.1, 0.5), Eigen::Vector3d(0.2, -0.9, 1.6));
  const Eigen::Vector3d p_W_m(0.25, -0.85, 1.45);
  const Eigen::Vector3d n_W = Eigen::Vector3d(0.1, 1.0, -0.3).normalized();
  PatchReference reference;
  reference.T_WI0 = T_WI0;
  const Eigen::Vector2d uv_px = PixelOf(*camera, T_WI, p_W_m);
  ASSERT_TRUE(camera->IsInImage(uv_px, kPatchPx));
  // Over half a patch (the warp's own step) the mapping's curvature is negligible: the
  // derivative at a point agrees to 1e-3 relative.
  const WarpProbe probe = MakeWarpProbe(*camera, T_WI, uv_px, WarpStepPx(kPatchPx));
  const auto A = WarpJacobian(reference, *camera, p_W_m, n_W, probe);
  ASSERT_TRUE(A.has_value());
  constexpr double kStepPx = 1e-3;
  Eigen::Matrix2d numeric;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector2d step = kStepPx * Eigen::Vector2d::Unit(axis);
    numeric.col(axis) = (MapThroughPlane(*camera, T_WI, T_WI0, p_W_m, n_W, uv_px + step) -
                         MapThroughPlane(*camera, T_WI, T_WI0, p_W_m, n_W, uv_px - step)) /
                        (2.0 * kStepPx);
  }
  EXPECT_LT((*A - numeric).norm() / numeric.norm(), 1e-3) << "warp\n" << *A << "\nnumeric\n" << numeric;
  // The view is far from the detection's: the mapping is no near-identity.
  EXPECT_GT((numeric - Eigen::Matrix2d::Identity()).norm(), 0.2);
}

TEST(PatchWarp, IdentityGivesTheSavedPatchAndLargeShrinksLeaveTheRegion) {
  cv::Mat image(240, 320, CV_8UC1);
  cv::RNG(3).fill(image, cv::RNG::UNIFORM, 0, 256);
  const Eigen::Vector2d uv_px(100.0, 80.0);
  const PatchReference reference = ReferenceAt(image, uv_px, CameraPose{});
  const auto same = WarpTemplate(reference, Eigen::Matrix2d::Identity(), kPatchPx);
  ASSERT_TRUE(same.has_value());
  EXPECT_EQ(cv::norm(*same, CopyPatch(image, 100, 80, kPatchPx), cv::NORM_INF), 0.0);
  // 33 px of region hold an 11 px template stretched up to 3.2x: its corners at ±5 A, at most
  // 16 px from the centre.
  EXPECT_TRUE(WarpTemplate(reference, 2.9 * Eigen::Matrix2d::Identity(), kPatchPx).has_value());
  EXPECT_TRUE(WarpTemplate(reference, 3.2 * Eigen::Matrix2d::Identity(), kPatchPx).has_value());
  EXPECT_FALSE(WarpTemplate(reference, 3.25 * Eigen::Matrix2d::Identity(), kPatchPx).has_value());
  // A corner near the image border keeps a clipped region: warps that need the cut-off side
  // have no template.
  const PatchReference clipped = ReferenceAt(image, Eigen::Vector2d(8.0, 80.0), CameraPose{});
  EXPECT_EQ(clipped.region.cols, 8 + kRegionPx / 2 + 1);
  EXPECT_TRUE(WarpTemplate(clipped, Eigen::Matrix2d::Identity(), kPatchPx).has_value());
  EXPECT_FALSE(WarpTemplate(clipped, 2.0 * Eigen::Matrix2d::Identity(), kPatchPx).has_value());
}

TEST(PatchWarp, APlaneSeenEdgeOnFromBehindOrBehindTheCameraHasNoWarp) {
  const auto camera = mimic::test::DavisonCamera();
  const Eigen::Vector3d p_W_m(0.0, 0.0, 2.0);
  const Eigen::Vector3d n_W = -Eigen::Vector3d::UnitZ();  // the wall z = 2 facing the origin
  PatchReference reference;
  reference.T_WI0 = LookAt(Eigen::Vector3d::Zero(), p_W_m);
  const auto jacobian_from = [&](const CameraPose& T_WI, const Eigen::Vector3d& n) {
    const WarpProbe probe = MakeWarpProbe(*camera, T_WI, PixelOf(*camera, T_WI, p_W_m), WarpStepPx(kPatchPx));
    return WarpJacobian(reference, *camera, p_W_m, n, probe);
  };
  ASSERT_TRUE(jacobian_from(reference.T_WI0, n_W).has_value());
  // Seen from behind the wall (z = 3 looking back at it): the back of the patch.
  EXPECT_FALSE(jacobian_from(LookAt(Eigen::Vector3d(0.2, 0.1, 3.0), p_W_m), n_W).has_value());
  // A plane whose normal is turned 90 degrees contains the viewing ray: edge on.
  const CameraPose grazing = LookAt(Eigen::Vector3d(0.0, 0.0, 0.5), p_W_m);
  EXPECT_FALSE(jacobian_from(grazing, Eigen::Vector3d::UnitX()).has_value());
  // A camera on the plane's side but looking away: the probe's rays meet the plane behind it.
  CameraPose away = LookAt(Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d(0.0, 0.0, -2.0));
  const WarpProbe probe = MakeWarpProbe(*camera, away, Eigen::Vector2d(160.0, 120.0), WarpStepPx(kPatchPx));
  EXPECT_FALSE(WarpJacobian(reference, *camera, p_W_m, n_W, probe).has_value());
}

// The warped template against what the camera really sees after walking toward an oblique
// plane: nearly the same patch, where the detection-time patch is not, and it is found where
// the plane's point projects.
TEST(PatchWarp, TheWarpedTemplateMatchesTheRenderedViewWhereTheSavedPatchDrifts) {
  const auto camera = mimic::test::DavisonCamera();
  // The floor 1.5 m below, seen 1.3 m ahead, then from 0.6 m further forward (2.0 → 1.7 m
  // from the point) and turned.
  const test::TexturedPlane floor = test::MakeTexturedPlane(
      Eigen::Vector3d(0.0, -1.5, 1.3), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), 11);
  const Eigen::Vector3d p_W_m(0.05, -1.5, 1.3);
  const CameraPose T_WI0 = LookAt(Eigen::Vector3d::Zero(), p_W_m);
  const CameraPose T_WI = LookAt(Eigen::Vector3d(0.15, 0.0, 0.6), Eigen::Vector3d(0.35, -1.5, 1.3));
  const cv::Mat image0 = test::RenderPlane(floor, *camera, T_WI0);
  const cv::Mat image = test::RenderPlane(floor, *camera, T_WI);
  const Eigen::Vector2d uv0_px = PixelOf(*camera, T_WI0, p_W_m).array().round();
  // The plane point that pixel centre really sees, and where the new view sees it.
  const Eigen::Vector3d seen_W_m = test::SeenOnPlane(*camera, T_WI0, uv0_px, floor.normal_W(), floor.origin_W_m);
  const Eigen::Vector2d truth_px = PixelOf(*camera, T_WI, seen_W_m);
  ASSERT_TRUE(camera->IsInImage(truth_px, kRegionPx));

  const PatchReference reference = ReferenceAt(image0, uv0_px, T_WI0);
  const WarpProbe probe = MakeWarpProbe(*camera, T_WI, truth_px, WarpStepPx(kPatchPx));
  const auto warped = WarpPatch(reference, *camera, seen_W_m, floor.normal_W(), probe, kPatchPx);
  ASSERT_TRUE(warped.has_value());
  const cv::Mat saved = CopyPatch(image0, static_cast<int>(uv0_px.x()), static_cast<int>(uv0_px.y()), kPatchPx);
  cv::Mat seen;
  cv::getRectSubPix(image, cv::Size(kPatchPx, kPatchPx), cv::Point2f(truth_px.x(), truth_px.y()), seen);
  const double warped_nssd = NormalizedSsd(*warped, seen);
  const double saved_nssd = NormalizedSsd(saved, seen);
  EXPECT_LT(warped_nssd, 0.02);
  EXPECT_GT(saved_nssd, 20.0 * warped_nssd);

  MatchingOptions options;
  PredictedMeasurement prediction;
  prediction.h_px = truth_px + Eigen::Vector2d(1.5, -1.0);
  prediction.S_px2 = 9.0 * Eigen::Matrix2d::Identity();
  const MatchResult match = SearchEllipse(image, PatchTemplate(*warped), prediction, options);
  ASSERT_TRUE(match.matched());
  EXPECT_LT((match.uv_px - truth_px).norm(), 0.2) << match.uv_px.transpose() << " vs " << truth_px.transpose();
}

}  // namespace
}  // namespace mimic::frontend
