// The search region: exactly the integer pixels of the n-sigma ellipse (or of a union of
// ellipses) whose patch fits in the image.

#include <gtest/gtest.h>

#include <cmath>

#include "frontend/image_patch.h"
#include "frontend/search_region.h"

namespace mimic::frontend {
namespace {

PredictedMeasurement Prediction(double u, double v, double suu, double suv, double svv) {
  PredictedMeasurement p;
  p.h_px = Eigen::Vector2d(u, v);
  p.S_px2 << suu, suv, suv, svv;
  return p;
}

bool InsideEllipse(const PredictedMeasurement& p, double n_sigma, int u, int v) {
  return MahalanobisSquared(p, Eigen::Vector2d(u, v)) <= n_sigma * n_sigma;
}

TEST(SearchRegion, EllipseHoldsExactlyThePixelsWithinNSigma) {
  const cv::Rect area(0, 0, 320, 240);
  for (const PredictedMeasurement& p :
       {Prediction(100.3, 80.7, 16.0, 0.0, 4.0), Prediction(160.0, 120.0, 30.0, 20.0, 25.0),
        Prediction(50.5, 60.5, 9.0, -8.0, 9.0)}) {
    const SearchRegion region = SearchRegion::FromEllipse(p, 3.0, area);
    int brute_force = 0;
    for (int v = 0; v < 240; ++v) {
      for (int u = 0; u < 320; ++u) {
        const bool inside = InsideEllipse(p, 3.0, u, v);
        brute_force += inside;
        EXPECT_EQ(region.Contains(u, v), inside) << u << "," << v;
      }
    }
    EXPECT_EQ(region.num_pixels(), brute_force);
    // For ellipses of a few hundred pixels the count is close to pi n^2 sqrt(det S).
    EXPECT_NEAR(region.num_pixels(), EllipseAreaPx2(p.S_px2, 3.0), 0.1 * EllipseAreaPx2(p.S_px2, 3.0));
  }
}

TEST(SearchRegion, ClippedToWherePatchesFit) {
  const cv::Rect area = PatchCentreArea(cv::Size(320, 240), 11);
  EXPECT_EQ(area, cv::Rect(5, 5, 310, 230));
  const SearchRegion region = SearchRegion::FromEllipse(Prediction(2.0, 3.0, 25.0, 0.0, 25.0), 3.0, area);
  ASSERT_FALSE(region.empty());
  for (const PixelRun& run : region.runs()) {
    EXPECT_GE(run.v_px, 5);
    EXPECT_GE(run.u_begin_px, 5);
  }
  EXPECT_TRUE(SearchRegion::FromEllipse(Prediction(-50.0, 3.0, 4.0, 0.0, 4.0), 3.0, area).empty());
}

TEST(SearchRegion, UnionCountsEachPixelOnce) {
  const cv::Rect area(0, 0, 320, 240);
  std::vector<PredictedMeasurement> along_a_line;
  for (int i = 0; i < 20; ++i) along_a_line.push_back(Prediction(100.0 + 1.5 * i, 120.0 - 0.5 * i, 9.0, 1.0, 6.0));
  const SearchRegion region = SearchRegion::FromEllipses(along_a_line, 3.0, area);
  int brute_force = 0;
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) {
      bool inside = false;
      for (const auto& p : along_a_line) inside = inside || InsideEllipse(p, 3.0, u, v);
      brute_force += inside;
      EXPECT_EQ(region.Contains(u, v), inside) << u << "," << v;
    }
  }
  EXPECT_EQ(region.num_pixels(), brute_force);
  for (size_t i = 1; i < region.runs().size(); ++i) {
    const PixelRun& a = region.runs()[i - 1];
    const PixelRun& b = region.runs()[i];
    EXPECT_TRUE(a.v_px < b.v_px || a.u_end_px < b.u_begin_px) << "runs overlap or touch";
  }
}

TEST(SearchRegion, ValidCovariance) {
  EXPECT_TRUE(IsValidInnovationCovariance(Prediction(0, 0, 4.0, 1.0, 4.0).S_px2));
  EXPECT_FALSE(IsValidInnovationCovariance(Prediction(0, 0, 1.0, 2.0, 1.0).S_px2));  // indefinite
  EXPECT_FALSE(IsValidInnovationCovariance(Prediction(0, 0, 0.0, 0.0, 1.0).S_px2));  // singular
  EXPECT_FALSE(IsValidInnovationCovariance(Prediction(0, 0, NAN, 0.0, 1.0).S_px2));
  Eigen::Matrix2d asymmetric;
  asymmetric << 4.0, 1.0, 0.0, 4.0;
  EXPECT_FALSE(IsValidInnovationCovariance(asymmetric));
}

TEST(SearchRegion, AreaAndMahalanobis) {
  const PredictedMeasurement p = Prediction(10.0, 20.0, 4.0, 0.0, 9.0);
  EXPECT_NEAR(EllipseAreaPx2(p.S_px2, 3.0), M_PI * 9.0 * 6.0, 1e-9);  // semi-axes 6 and 9 px
  EXPECT_NEAR(MahalanobisSquared(p, Eigen::Vector2d(12.0, 23.0)), 1.0 + 1.0, 1e-12);
}

}  // namespace
}  // namespace mimic::frontend
