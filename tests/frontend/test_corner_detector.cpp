// Detection against known truth: rectangles drawn at known positions, predicted features that
// the search boxes must avoid.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "frontend/corner_detector.h"
#include "frontend/image_patch.h"

namespace mimic::frontend {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr uchar kBackground = 40;
constexpr uchar kForeground = 200;

// A filled rectangle covering pixels x0..x1, y0..y1: its outline runs half a pixel outside
// those pixel centres, so its corners are at (x0 - 0.5, y0 - 0.5), (x1 + 0.5, y0 - 0.5), ...
struct Rectangle {
  int x0, y0, x1, y1;
  std::vector<Eigen::Vector2d> Corners() const {
    return {{x0 - 0.5, y0 - 0.5}, {x1 + 0.5, y0 - 0.5}, {x0 - 0.5, y1 + 0.5}, {x1 + 0.5, y1 + 0.5}};
  }
};

cv::Mat Draw(const std::vector<Rectangle>& rectangles, double blur_sigma_px = 0.0) {
  cv::Mat image(kHeight, kWidth, CV_8UC1, cv::Scalar(kBackground));
  for (const Rectangle& r : rectangles) {
    cv::rectangle(image, cv::Point(r.x0, r.y0), cv::Point(r.x1, r.y1), cv::Scalar(kForeground), cv::FILLED);
  }
  if (blur_sigma_px > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_sigma_px);
  return image;
}

double DistanceToNearest(const Eigen::Vector2d& uv, const std::vector<Eigen::Vector2d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : points) best = std::min(best, (uv - p).norm());
  return best;
}

// A 30x30 box around the point.
cv::Rect BoxAround(const Eigen::Vector2d& uv) {
  return cv::Rect(static_cast<int>(uv.x()) - 15, static_cast<int>(uv.y()) - 15, 30, 30);
}

TEST(FindBestCorner, FindsEachRectangleCornerWithinOnePixel) {
  const Rectangle rect{100, 80, 159, 129};
  for (double blur : {0.0, 1.0}) {
    const cv::Mat image = Draw({rect}, blur);
    for (const Eigen::Vector2d& corner : rect.Corners()) {
      const auto found = FindBestCorner(image, BoxAround(corner), DetectionOptions());
      ASSERT_TRUE(found.has_value()) << "corner " << corner.transpose();
      EXPECT_LT((found->uv_px - corner).norm(), 1.0)
          << "blur " << blur << ": corner " << corner.transpose() << " found at " << found->uv_px.transpose();
      EXPECT_GE(found->min_eigenvalue_grey2, DetectionOptions().min_eigenvalue_grey2);
    }
  }
}

TEST(FindBestCorner, BoxWindowAloneLandsOffTheCorner) {
  // Without refinement the best 11x11 window holds the corner but is not centred on it (the
  // score is flat while both edges stay inside the window); refinement is what centres it.
  const Rectangle rect{100, 80, 159, 129};
  const cv::Mat image = Draw({rect});
  DetectionOptions options;
  options.refine_corner = false;
  const Eigen::Vector2d corner = rect.Corners()[0];
  const auto found = FindBestCorner(image, BoxAround(corner), options);
  ASSERT_TRUE(found.has_value());
  const double offset_px = (found->uv_px - corner).cwiseAbs().maxCoeff();
  EXPECT_LE(offset_px, options.patch_size_px / 2 + 0.5);
  std::printf("box-window corner offset without refinement: %.1f px\n", offset_px);
}

TEST(FindBestCorner, ReturnsTheBestWindowAndItsPatch) {
  const cv::Mat image = Draw({{100, 80, 159, 129}, {200, 150, 230, 170}}, 1.0);
  DetectionOptions options;
  options.refine_corner = false;
  const cv::Rect box(60, 40, 80, 60);
  const auto found = FindBestCorner(image, box, options);
  ASSERT_TRUE(found.has_value());
  double brute_best = -1.0;
  for (int v = box.y; v < box.y + box.height; ++v) {
    for (int u = box.x; u < box.x + box.width; ++u) {
      brute_best = std::max(brute_best, MinEigenvalueAt(image, u, v, options.patch_size_px));
    }
  }
  EXPECT_NEAR(found->min_eigenvalue_grey2, brute_best, 1e-9);
  const int u = static_cast<int>(found->uv_px.x());
  const int v = static_cast<int>(found->uv_px.y());
  EXPECT_NEAR(MinEigenvalueAt(image, u, v, options.patch_size_px), found->min_eigenvalue_grey2, 1e-9);
  ASSERT_EQ(found->patch.size(), cv::Size(11, 11));
  EXPECT_EQ(found->patch.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(found->patch, CopyPatch(image, u, v, 11), cv::NORM_INF), 0.0);
  EXPECT_NE(found->patch.data, image.data);  // a copy, not a view
}

TEST(RefineCorner, FindsTheSubPixelCorner) {
  const Rectangle rect{100, 80, 159, 129};
  double worst_sharp = 0.0, worst_blurred = 0.0;
  for (double blur : {0.0, 1.0}) {
    const cv::Mat image = Draw({rect}, blur);
    for (const Eigen::Vector2d& corner : rect.Corners()) {
      // Start 4 px inside the rectangle, where the box-window score peaks.
      const Eigen::Vector2d inward = corner + 4.0 * (Eigen::Vector2d(130.0, 105.0) - corner).cwiseSign();
      const auto refined = RefineCorner(image, static_cast<int>(inward.x()), static_cast<int>(inward.y()), 11);
      ASSERT_TRUE(refined.has_value());
      const double error = (*refined - corner).norm();
      EXPECT_LT(error, 0.2) << "blur " << blur << " corner " << corner.transpose() << " -> " << refined->transpose();
      (blur > 0.0 ? worst_blurred : worst_sharp) = std::max(blur > 0.0 ? worst_blurred : worst_sharp, error);
    }
  }
  std::printf("refined corner error: sharp %.3f px, blurred %.3f px\n", worst_sharp, worst_blurred);
  // An edge has no corner.
  EXPECT_FALSE(RefineCorner(Draw({{100, 0, 319, 239}}), 100, 120, 11).has_value());
  EXPECT_FALSE(RefineCorner(cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(7)), 100, 120, 11).has_value());
}

TEST(FindBestCorner, EdgesAndFlatRegionsAreNoCorners) {
  const cv::Mat image = Draw({{100, 0, 319, 239}});  // one vertical edge at x = 99.5
  EXPECT_LT(MinEigenvalueAt(image, 100, 120, 11), 1e-9);
  EXPECT_GT(MinEigenvalueAt(Draw({{100, 80, 159, 129}}), 100, 80, 11), 165.0);
  EXPECT_FALSE(FindBestCorner(image, cv::Rect(60, 90, 80, 60), DetectionOptions()).has_value());
  EXPECT_FALSE(FindBestCorner(image, cv::Rect(200, 90, 80, 60), DetectionOptions()).has_value());
}

TEST(FindBestCorner, StaysAwayFromTheImageBorder) {
  // A rectangle touching the top-left border: its corner there is not taken.
  const cv::Mat image = Draw({{0, 0, 40, 30}});
  const DetectionOptions options;
  const auto found = FindBestCorner(image, cv::Rect(0, 0, 80, 60), options);
  ASSERT_TRUE(found.has_value());
  EXPECT_GE(found->uv_px.x(), options.image_margin_px);
  EXPECT_GE(found->uv_px.y(), options.image_margin_px);
  EXPECT_LT((found->uv_px - Eigen::Vector2d(40.5, 30.5)).norm(), 1.0);  // the inner corner
}

TEST(IsBoxFree, UsesTheSeparation) {
  const cv::Rect box(100, 100, 80, 60);  // pixel centres 100..179 x 100..159
  EXPECT_FALSE(IsBoxFree(box, {{140.0, 130.0}}, 10));
  EXPECT_FALSE(IsBoxFree(box, {{189.0, 130.0}}, 10));  // 10 px right of the last column
  EXPECT_TRUE(IsBoxFree(box, {{189.5, 130.0}}, 10));
  EXPECT_TRUE(IsBoxFree(box, {{90.0, 89.0}}, 10));     // 11 px above
  EXPECT_TRUE(IsBoxFree(box, {{NAN, 130.0}}, 10));
  EXPECT_TRUE(IsBoxFree(box, {}, 10));
}

// Rectangles over the whole image: corners everywhere.
std::vector<Rectangle> Grid() {
  std::vector<Rectangle> rects;
  for (int y = 20; y < kHeight - 30; y += 40) {
    for (int x = 20; x < kWidth - 30; x += 40) rects.push_back({x, y, x + 19, y + 19});
  }
  return rects;
}

TEST(FeatureDetector, AvoidsRegionsWithPredictedFeatures) {
  const cv::Mat image = Draw(Grid(), 0.8);
  // Features predicted every 12 px over the left 60 % of the image.
  std::vector<Eigen::Vector2d> predicted;
  for (int v = 0; v < kHeight; v += 12) {
    for (int u = 0; u < 190; u += 12) predicted.push_back(Eigen::Vector2d(u, v));
  }
  DetectionOptions options;
  options.max_box_attempts = 20;
  int detections = 0;
  for (int seed = 0; seed < 20; ++seed) {
    options.random_seed = seed;
    FeatureDetector detector(options);
    const DetectionResult r = detector.Detect(image, predicted);
    if (r.outcome == DetectionOutcome::kNoFreeBox) continue;
    EXPECT_TRUE(IsBoxFree(r.box_px, predicted, options.feature_separation_px));
    ASSERT_TRUE(r.detected()) << ToString(r.outcome);
    ++detections;
    // Refinement may move the centre up to half a patch out of the box, no further.
    const int half = options.patch_size_px / 2;
    const cv::Rect grown(r.box_px.x - half, r.box_px.y - half, r.box_px.width + 2 * half, r.box_px.height + 2 * half);
    EXPECT_TRUE(grown.contains(cv::Point(static_cast<int>(r.corner.uv_px.x()), static_cast<int>(r.corner.uv_px.y()))));
    EXPECT_GT(r.corner.uv_px.x(), 180.0 + options.feature_separation_px - half);
    // A drawn corner, not some other texture.
    std::vector<Eigen::Vector2d> corners;
    for (const Rectangle& rect : Grid()) for (const auto& c : rect.Corners()) corners.push_back(c);
    EXPECT_LT(DistanceToNearest(r.corner.uv_px, corners), 1.0);
  }
  EXPECT_GE(detections, 10);
}

TEST(FeatureDetector, ReportsWhenEveryBoxIsTaken) {
  const cv::Mat image = Draw(Grid());
  std::vector<Eigen::Vector2d> everywhere;
  for (int v = 0; v < kHeight; v += 20) {
    for (int u = 0; u < kWidth; u += 20) everywhere.push_back(Eigen::Vector2d(u, v));
  }
  FeatureDetector detector{DetectionOptions()};
  const DetectionResult r = detector.Detect(image, everywhere);
  EXPECT_EQ(r.outcome, DetectionOutcome::kNoFreeBox);
  EXPECT_TRUE(r.box_px.empty());
  // An image smaller than a box has no box either.
  EXPECT_EQ(detector.Detect(cv::Mat(50, 50, CV_8UC1, cv::Scalar(0)), {}).outcome, DetectionOutcome::kNoFreeBox);
}

TEST(FeatureDetector, ReportsAFlatBox) {
  FeatureDetector detector{DetectionOptions()};
  const DetectionResult r = detector.Detect(cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(90)), {});
  EXPECT_EQ(r.outcome, DetectionOutcome::kNoCorner);
  EXPECT_EQ(r.box_px.size(), cv::Size(80, 60));
  EXPECT_STREQ(ToString(r.outcome), "no-corner");
}

TEST(FeatureDetector, IsDeterministicForASeed) {
  const cv::Mat image = Draw(Grid(), 0.8);
  FeatureDetector a{DetectionOptions()}, b{DetectionOptions()};
  for (int i = 0; i < 5; ++i) {
    const DetectionResult ra = a.Detect(image, {});
    const DetectionResult rb = b.Detect(image, {});
    EXPECT_EQ(ra.box_px, rb.box_px);
    EXPECT_EQ(ra.corner.uv_px, rb.corner.uv_px);
  }
}

TEST(FeatureDetector, KeepsBoxesInsideTheAllowedRegion) {
  const cv::Mat image = Draw(Grid(), 0.8);
  FeatureDetector detector{DetectionOptions()};
  const cv::Rect allowed(150, 100, 120, 100);
  for (int i = 0; i < 10; ++i) {
    const DetectionResult r = detector.Detect(image, {}, allowed);
    EXPECT_EQ(r.box_px & allowed, r.box_px);
  }
}

}  // namespace
}  // namespace mimic::frontend
