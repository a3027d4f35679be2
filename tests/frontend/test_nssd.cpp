// The normalized SSD: its exact value on known patches, its invariance to gain and offset, and
// the fast scorer (PatchTemplate) against the definition.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/core.hpp>

#include "frontend/nssd.h"
#include "frontend/patch_template.h"
#include "frontend/window_sums.h"

namespace mimic::frontend {
namespace {

cv::Mat Row(std::initializer_list<uchar> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_8UC1);
  int i = 0;
  for (uchar v : values) m.at<uchar>(0, i++) = v;
  return m;
}

// Uniform random grey values in [lo, hi].
cv::Mat RandomImage(int rows, int cols, int lo, int hi, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat m(rows, cols, CV_8UC1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m.at<uchar>(r, c) = static_cast<uchar>(lo + rng() % (hi - lo + 1));
  }
  return m;
}

TEST(NormalizedSsd, ExactValuesOfKnownPatches) {
  // Normalized: a = (-1, -1, 1, 1), b = (-1, 1, -1, 1): squared differences (0, 4, 4, 0).
  EXPECT_DOUBLE_EQ(NormalizedSsd(Row({0, 0, 100, 100}), Row({0, 100, 0, 100})), 2.0);
  // b = (0, 0, 0, 100): ncc = 1/sqrt(3), so NSSD = 2 - 2/sqrt(3).
  EXPECT_NEAR(NormalizedSsd(Row({0, 0, 100, 100}), Row({0, 0, 0, 100})), 2.0 - 2.0 / std::sqrt(3.0), 1e-12);
  // Identical and inverted patches: the two ends of the range.
  EXPECT_NEAR(NormalizedSsd(Row({10, 50, 20, 90}), Row({10, 50, 20, 90})), 0.0, 1e-12);
  EXPECT_NEAR(NormalizedSsd(Row({10, 50, 20, 90}), Row({90, 50, 80, 10})), 4.0, 1e-12);
}

TEST(NormalizedSsd, InvariantToGainAndOffset) {
  const cv::Mat a = RandomImage(11, 11, 20, 110, 1);
  cv::Mat exact;
  a.convertTo(exact, CV_8UC1, 2.0, 7.0);  // integer gain: no rounding, NSSD exactly 0
  EXPECT_NEAR(NormalizedSsd(a, exact), 0.0, 1e-12);
  cv::Mat rounded;
  a.convertTo(rounded, CV_8UC1, 1.37, -15.0);  // rounding to integers leaves a trace only
  EXPECT_LT(NormalizedSsd(a, rounded), 1e-3);
  EXPECT_GT(NormalizedSsd(a, RandomImage(11, 11, 20, 110, 2)), 1.0);  // unrelated patches
}

TEST(NormalizedSsd, FlatPatchHasNoScore) {
  const cv::Mat flat(11, 11, CV_8UC1, cv::Scalar(128));
  EXPECT_TRUE(std::isinf(NormalizedSsd(flat, RandomImage(11, 11, 0, 255, 3))));
  EXPECT_EQ(ComputePatchStatistics(flat).stddev_grey, 0.0);
}

TEST(PatchStatistics, MeanAndPopulationStddev) {
  const PatchStatistics s = ComputePatchStatistics(Row({0, 0, 100, 100}));
  EXPECT_DOUBLE_EQ(s.mean_grey, 50.0);
  EXPECT_DOUBLE_EQ(s.stddev_grey, 50.0);
}

class PatchTemplateSizes : public ::testing::TestWithParam<int> {};

TEST_P(PatchTemplateSizes, ScoreEqualsDefinitionAtEveryPosition) {
  const int size = GetParam();
  const int half = size / 2;
  const cv::Mat image = RandomImage(40, 50, 0, 255, 10 + size);
  const cv::Mat patch = image(cv::Rect(7, 9, size, size)).clone();
  const PatchTemplate t(patch);
  EXPECT_NEAR(t.stddev_grey(), ComputePatchStatistics(patch).stddev_grey, 1e-9);
  EXPECT_NEAR(t.mean_grey(), ComputePatchStatistics(patch).mean_grey, 1e-9);
  for (int v = half; v < image.rows - half; v += 3) {
    for (int u = half; u < image.cols - half; u += 2) {
      const cv::Mat window = image(cv::Rect(u - half, v - half, size, size));
      const PatchScore fast = t.ScoreAt(image, u, v);
      const PatchScore scalar = t.ScoreAtScalar(image, u, v);
      EXPECT_EQ(fast.normalized_ssd, scalar.normalized_ssd) << u << "," << v;
      EXPECT_EQ(fast.stddev_grey, scalar.stddev_grey);
      EXPECT_NEAR(fast.normalized_ssd, NormalizedSsd(patch, window), 1e-9) << u << "," << v;
      EXPECT_NEAR(fast.stddev_grey, ComputePatchStatistics(window).stddev_grey, 1e-9);
    }
  }
  // Where it was cut, the patch matches itself exactly.
  EXPECT_NEAR(t.ScoreAt(image, 7 + half, 9 + half).normalized_ssd, 0.0, 1e-12);
}

TEST_P(PatchTemplateSizes, SearchPiecesAgreeWithTheScore) {
  // Window sums + cross term + rank key (what active search uses) order positions exactly as
  // the NSSD does, and the window sums equal the patch's own.
  const int size = GetParam();
  const int half = size / 2;
  const cv::Mat image = RandomImage(40, 50, 0, 255, 20 + size);
  const PatchTemplate t(image(cv::Rect(11, 6, size, size)).clone());
  const cv::Rect centres(half, half, image.cols - 2 * half, image.rows - 2 * half);
  const WindowSums sums(image, centres, size);
  double previous_key = 0.0, previous_nssd = 0.0;
  bool first = true;
  for (int v = centres.y; v < centres.y + centres.height; v += 2) {
    for (int u = centres.x; u < centres.x + centres.width; u += 3) {
      const cv::Mat window = image(cv::Rect(u - half, v - half, size, size));
      EXPECT_EQ(sums.sum(u, v), static_cast<std::int64_t>(cv::sum(window)[0]));
      EXPECT_EQ(sums.sum_sq(u, v), static_cast<std::int64_t>(window.dot(window)));
      const std::int64_t cross = t.CrossSumAt(image, u, v);
      EXPECT_EQ(cross, static_cast<std::int64_t>(window.dot(t.patch())));
      std::vector<std::int32_t> run;
      t.CrossSumsOfRun(image, v, u - 1, u + 1, &run);
      EXPECT_EQ(run[1], cross);
      const std::int64_t n_var = t.ImageNVariance(sums.sum(u, v), sums.sum_sq(u, v));
      const double n_cov = static_cast<double>(t.NCovariance(sums.sum(u, v), cross));
      const double key = n_cov * std::abs(n_cov) / static_cast<double>(n_var);
      const double nssd = t.ScoreAt(image, u, v).normalized_ssd;
      if (!first && std::abs(nssd - previous_nssd) > 1e-9) {
        EXPECT_EQ(key > previous_key, nssd < previous_nssd) << u << "," << v;
      }
      previous_key = key;
      previous_nssd = nssd;
      first = false;
    }
  }
}

// 3 to 7 are narrower than one 8-pixel load (scalar path); 9 to 15 take two overlapping loads
// per row (11 is the paper's size), 17 and 21 three.
INSTANTIATE_TEST_SUITE_P(Sizes, PatchTemplateSizes, ::testing::Values(3, 5, 7, 9, 11, 15, 17, 21));

TEST_P(PatchTemplateSizes, CrossSumsOfRunsUpToTheImageBorder) {
  const int size = GetParam();
  const int half = size / 2;
  const cv::Mat image = RandomImage(30, 41, 0, 255, 30 + size);
  const PatchTemplate t(image(cv::Rect(3, 2, size, size)).clone());
  std::vector<std::int32_t> cross;
  for (int v = half; v < image.rows - half; v += 5) {
    for (int begin = half; begin < image.cols - half; begin += 3) {
      for (int end = begin; end <= image.cols - half; end += 7) {
        t.CrossSumsOfRun(image, v, begin, end, &cross);
        ASSERT_EQ(static_cast<int>(cross.size()), end - begin);
        for (int u = begin; u < end; ++u) {
          const cv::Mat window = image(cv::Rect(u - half, v - half, size, size));
          ASSERT_EQ(cross[u - begin], static_cast<std::int64_t>(window.dot(t.patch()))) << u << "," << v;
        }
      }
    }
  }
}

TEST(PatchTemplate, SaturatedImagePatchDoesNotOverflow) {
  // The largest sums a 63x63 patch can produce (all 255) must stay exact.
  const cv::Mat image = RandomImage(63, 63, 250, 255, 4);
  const PatchTemplate t(image);
  EXPECT_NEAR(t.ScoreAt(image, 31, 31).normalized_ssd, 0.0, 1e-12);
  const cv::Mat white(63, 63, CV_8UC1, cv::Scalar(255));
  EXPECT_TRUE(std::isinf(t.ScoreAt(white, 31, 31).normalized_ssd));
}

TEST(PatchTemplate, WorksOnImageViews) {
  // A non-continuous view (an ROI of a larger image) is read row by row.
  const cv::Mat big = RandomImage(60, 80, 0, 255, 5);
  const cv::Mat view = big(cv::Rect(10, 5, 50, 40));
  const cv::Mat patch = view(cv::Rect(20, 15, 11, 11)).clone();
  const PatchTemplate t(patch);
  EXPECT_NEAR(t.ScoreAt(view, 25, 20).normalized_ssd, 0.0, 1e-12);
}

}  // namespace
}  // namespace mimic::frontend
