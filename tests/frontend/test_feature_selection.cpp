// Which features are measured: at most max_measured_per_frame visible, searchable ones, the
// most uncertain first; and when new features are sought.

#include <gtest/gtest.h>

#include "frontend/feature_selection.h"

namespace mimic::frontend {
namespace {

const cv::Size kImage(320, 240);
constexpr int kPatch = 11;

SelectionCandidate Candidate(double u, double v, double sigma_px, bool in_view = true) {
  SelectionCandidate c;
  c.prediction.h_px = Eigen::Vector2d(u, v);
  c.prediction.S_px2 = Eigen::Matrix2d::Identity() * sigma_px * sigma_px;
  c.in_view = in_view;
  return c;
}

TEST(SelectFeatures, MostUncertainFirstUpToTheLimit) {
  std::vector<SelectionCandidate> candidates;
  for (int i = 0; i < 15; ++i) candidates.push_back(Candidate(20.0 + 18.0 * i, 120.0, 1.0 + 0.5 * i));
  const FeatureSelection s = SelectFeaturesToMeasure(candidates, kImage, kPatch, SelectionOptions(), MatchingOptions());
  EXPECT_EQ(s.num_visible, 15);
  ASSERT_EQ(s.to_measure.size(), 10u);  // max_measured_per_frame
  // Sigma grows with the index, so the last ten, largest first.
  for (int k = 0; k < 10; ++k) EXPECT_EQ(s.to_measure[k], 14 - k);
  EXPECT_TRUE(s.not_searchable.empty());
}

TEST(SelectFeatures, SkipsInvisibleAndUnsearchable) {
  const std::vector<SelectionCandidate> candidates = {
      Candidate(100.0, 100.0, 2.0),
      Candidate(100.0, 100.0, 50.0),         // ellipse pi 150^2 px^2: too large
      Candidate(-30.0, 100.0, 2.0),          // left of the image
      Candidate(316.0, 100.0, 2.0),          // its patch would leave the image
      Candidate(200.0, 100.0, 3.0, false),   // the backend says it is not in view
      Candidate(150.0, 60.0, 3.0),
  };
  SelectionCandidate invalid = Candidate(120.0, 120.0, 2.0);
  invalid.prediction.S_px2(0, 0) = -1.0;
  std::vector<SelectionCandidate> all = candidates;
  all.push_back(invalid);
  const FeatureSelection s = SelectFeaturesToMeasure(all, kImage, kPatch, SelectionOptions(), MatchingOptions());
  EXPECT_EQ(s.num_visible, 4);  // 0, 1, 5 and the invalid one
  EXPECT_EQ(s.to_measure, (std::vector<int>{5, 0}));
  EXPECT_EQ(s.not_searchable, (std::vector<int>{1, 6}));
}

TEST(SelectFeatures, OrdersByTraceAndKeepsTiesInMapOrder) {
  std::vector<SelectionCandidate> candidates = {Candidate(50, 50, 2.0), Candidate(80, 50, 2.0), Candidate(110, 50, 1.0)};
  candidates[2].prediction.S_px2 << 6.0, 1.0, 1.0, 3.0;  // trace 9 > 8
  SelectionOptions options;
  options.max_measured_per_frame = 2;
  const FeatureSelection s = SelectFeaturesToMeasure(candidates, kImage, kPatch, options, MatchingOptions());
  EXPECT_EQ(s.to_measure, (std::vector<int>{2, 0}));
}

TEST(ShouldDetectNewFeatures, WhileTooFewAreVisible) {
  const SelectionOptions selection;   // keep 12 visible
  const DetectionOptions detection;   // at most 2 initializing
  EXPECT_TRUE(ShouldDetectNewFeatures(11, 0, selection, detection));
  EXPECT_TRUE(ShouldDetectNewFeatures(0, 1, selection, detection));
  EXPECT_FALSE(ShouldDetectNewFeatures(12, 0, selection, detection));
  EXPECT_FALSE(ShouldDetectNewFeatures(4, 2, selection, detection));
}

}  // namespace
}  // namespace mimic::frontend
