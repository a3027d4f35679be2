// The normal hypotheses of a warped patch (frontend/patch_normal.h): their fan around the
// detection ray, and the choice among them on rendered views of a plane whose normal is not
// the detection ray (the floor seen from standing height).

#include <gtest/gtest.h>

#include <cmath>

#include "frontend/patch_normal.h"
#include "tests/frontend/plane_view.h"
#include "tests/test_calibrations.h"

namespace mimic::frontend {
namespace {

using test::kPatchPx;
using test::kRegionPx;
using test::LookAt;
using test::PixelOf;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / core::kRadiansPerDegree;
}

TEST(PatchNormal, HypothesesFanAroundTheDetectionRayAtTheRingTilts) {
  MatchingOptions options;
  options.warp_normal_rings = 3;
  options.warp_normal_azimuths = 8;
  options.warp_normal_max_tilt_rad = 60.0 * core::kRadiansPerDegree;
  const Eigen::Vector3d n0 = Eigen::Vector3d(0.2, 0.8, -0.5).normalized();
  const PatchNormal normal(n0, options);
  ASSERT_EQ(normal.hypotheses_W().size(), 1u + 3u * 8u);
  EXPECT_EQ(normal.best_index(), 0);
  EXPECT_LT((normal.best_W() - n0).norm(), 1e-12);
  for (size_t k = 0; k < normal.hypotheses_W().size(); ++k) {
    const Eigen::Vector3d& n = normal.hypotheses_W()[k];
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    const int ring = k == 0 ? 0 : 1 + static_cast<int>((k - 1) / 8);
    EXPECT_NEAR(AngleDeg(n, n0), 20.0 * ring, 1e-9) << "hypothesis " << k;
  }
  // Two neighbours on a ring are 45 degrees of azimuth apart.
  const double chord = (normal.hypotheses_W()[1] - normal.hypotheses_W()[2]).norm();
  EXPECT_NEAR(chord, 2.0 * std::sin(20.0 * core::kRadiansPerDegree) * std::sin(22.5 * core::kRadiansPerDegree), 1e-12);
}

TEST(PatchNormal, LowestScoreSumWinsAndTiesStayWithTheDetectionRay) {
  MatchingOptions options;
  options.warp_normal_rings = 1;
  options.warp_normal_azimuths = 3;
  PatchNormal normal(Eigen::Vector3d::UnitZ(), options);
  normal.AddScores({0.2, 0.2, 0.2, 0.2});
  EXPECT_EQ(normal.best_index(), 0);
  normal.AddScores({0.3, 0.1, 0.25, 0.4});
  EXPECT_EQ(normal.best_index(), 1);
  normal.AddScores({0.1, 0.4, 0.1, 0.1});
  EXPECT_EQ(normal.best_index(), 2);  // sums 0.6, 0.7, 0.55, 0.7
  EXPECT_NEAR(normal.score_sums()[2], 0.55, 1e-12);
  // n0 catches up exactly: the tie goes back to it.
  normal.AddScores({0.0, 0.1, 0.05, 0.1});  // sums 0.6, 0.8, 0.6, 0.8
  EXPECT_EQ(normal.best_index(), 0);
}

// A floor point seen 40 degrees below the horizon; the user then walks 0.8 m toward it in
// steps, turning to keep it in view. The floor's normal (up) is 50 degrees from the detection
// ray; the views tell the hypotheses apart and the nearest to up wins.
TEST(PatchNormal, TheFloorsNormalWinsOverFacingTheDetectingCamera) {
  const auto camera = mimic::test::DavisonCamera();
  const test::TexturedPlane floor = test::MakeTexturedPlane(
      Eigen::Vector3d(0.0, -1.5, 1.8), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), 5);
  const Eigen::Vector3d p_W_m(0.0, -1.5, 1.8);
  const CameraPose T_WI0 = LookAt(Eigen::Vector3d::Zero(), p_W_m);
  const cv::Mat image0 = test::RenderPlane(floor, *camera, T_WI0);
  const Eigen::Vector2d uv0_px = PixelOf(*camera, T_WI0, p_W_m).array().round();
  const Eigen::Vector3d n0_W = -(T_WI0.R_WI * camera->Unproject(uv0_px)).normalized();
  const Eigen::Vector3d up_W = Eigen::Vector3d::UnitY();
  ASSERT_GT(AngleDeg(n0_W, up_W), 45.0);

  MatchingOptions options;  // the defaults: 3 rings to 60 degrees, 8 azimuths
  PatchNormal normal(n0_W, options);
  const PatchReference reference = MakePatchReference(image0, uv0_px, kRegionPx, T_WI0);
  const Eigen::Vector3d seen_W_m = test::SeenOnPlane(*camera, T_WI0, uv0_px, up_W, p_W_m);
  constexpr int kViews = 8;
  for (int i = 1; i <= kViews; ++i) {
    const double walked_m = 0.1 * i;
    const CameraPose T_WI = LookAt(Eigen::Vector3d(0.02 * i, 0.0, walked_m), p_W_m + Eigen::Vector3d(0.1, 0.0, 0.0));
    const cv::Mat image = test::RenderPlane(floor, *camera, T_WI);
    const std::vector<double> scores = ScoreNormals(normal, reference, *camera, seen_W_m, T_WI, image,
                                                    PixelOf(*camera, T_WI, seen_W_m), kPatchPx);
    ASSERT_EQ(scores.size(), normal.hypotheses_W().size()) << "view " << i;
    normal.AddScores(scores);
  }
  // The grid's nearest hypothesis to up is within half a ring step (10 degrees) plus half an
  // azimuth step; the winner must be that close, and far closer than n0.
  EXPECT_LT(AngleDeg(normal.best_W(), up_W), 15.0) << "best " << normal.best_index();
  EXPECT_NE(normal.best_index(), 0);
}

}  // namespace
}  // namespace mimic::frontend
