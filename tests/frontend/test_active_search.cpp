// Active search against known truth: a textured image shifted by a known (integer or
// sub-pixel) offset, searched inside the 3-sigma ellipse around the unshifted position.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <opencv2/imgproc.hpp>

#include "frontend/active_search.h"
#include "frontend/image_patch.h"

namespace mimic::frontend {
namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kPatch = 11;

// Smooth random texture as float grey levels: blurred noise stretched to [20, 235], so that
// sub-pixel shifts interpolate faithfully and every patch has texture.
cv::Mat Texture(unsigned seed) {
  cv::Mat noise(kHeight, kWidth, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 2.0);
  cv::normalize(smooth, smooth, 20.0, 235.0, cv::NORM_MINMAX);
  return smooth;
}

cv::Mat ToGrey(const cv::Mat& f) {
  cv::Mat g;
  f.convertTo(g, CV_8UC1);
  return g;
}

// The texture moved by (du, dv): what was at p is at p + (du, dv).
cv::Mat Shifted(const cv::Mat& texture, double du, double dv) {
  const cv::Matx23d move(1.0, 0.0, du, 0.0, 1.0, dv);
  cv::Mat out;
  cv::warpAffine(texture, out, move, texture.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return ToGrey(out);
}

PredictedMeasurement Prediction(double u, double v, double sigma_px) {
  PredictedMeasurement p;
  p.h_px = Eigen::Vector2d(u, v);
  p.S_px2 = Eigen::Matrix2d::Identity() * sigma_px * sigma_px;
  return p;
}

class ActiveSearch : public ::testing::Test {
 protected:
  ActiveSearch() : texture_(Texture(7)), image0_(ToGrey(texture_)), patch_(CopyPatch(image0_, kU, kV, kPatch)) {}
  static constexpr int kU = 160;
  static constexpr int kV = 120;
  cv::Mat texture_;
  cv::Mat image0_;
  PatchTemplate patch_;
  MatchingOptions options_;
};

TEST_F(ActiveSearch, FindsIntegerShift) {
  const cv::Mat image = Shifted(texture_, 5.0, -3.0);
  const MatchResult r = SearchEllipse(image, patch_, Prediction(kU, kV, 4.0), options_);
  ASSERT_TRUE(r.matched()) << ToString(r.outcome);
  EXPECT_EQ(r.status(), MatchStatus::kMatched);
  EXPECT_NEAR(r.uv_px.x(), kU + 5.0, 0.1);
  EXPECT_NEAR(r.uv_px.y(), kV - 3.0, 0.1);
  EXPECT_LT(r.normalized_ssd, 0.01);
  EXPECT_GT(r.num_candidates, 400);  // a 3x4 px radius disc: about pi 144 = 452 pixels
}

TEST_F(ActiveSearch, FindsSubPixelShiftWithinHalfAPixel) {
  double worst_px = 0.0;
  for (const Eigen::Vector2d& shift : {Eigen::Vector2d(2.3, -1.6), Eigen::Vector2d(-3.7, 4.2),
                                       Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(-6.25, 0.8)}) {
    const cv::Mat image = Shifted(texture_, shift.x(), shift.y());
    const MatchResult r = SearchEllipse(image, patch_, Prediction(kU, kV, 4.0), options_);
    ASSERT_TRUE(r.matched()) << ToString(r.outcome);
    const double error_px = (r.uv_px - (Eigen::Vector2d(kU, kV) + shift)).norm();
    EXPECT_LT(error_px, 0.5) << "shift " << shift.transpose();
    worst_px = std::max(worst_px, error_px);
  }
  RecordProperty("worst_subpixel_error_px", std::to_string(worst_px));
  std::printf("worst sub-pixel error: %.3f px\n", worst_px);
}

TEST_F(ActiveSearch, WithoutRefinementReturnsTheBestPixel) {
  options_.refine_subpixel = false;
  const cv::Mat image = Shifted(texture_, 2.3, -1.6);
  const MatchResult r = SearchEllipse(image, patch_, Prediction(kU, kV, 4.0), options_);
  ASSERT_TRUE(r.matched());
  // An integer pixel next to the truth (162.3, 118.4); which one depends on the texture.
  EXPECT_EQ(r.uv_px, r.uv_px.array().round().matrix());
  EXPECT_LT((r.uv_px - Eigen::Vector2d(kU + 2.3, kV - 1.6)).cwiseAbs().maxCoeff(), 1.0);
}

TEST_F(ActiveSearch, FailsWhenTheTruthLiesOutsideTheEllipse) {
  // 12 px away, with a 3-sigma radius of 6 px: the best candidate is a poor match.
  const cv::Mat image = Shifted(texture_, 12.0, 0.0);
  const MatchResult r = SearchEllipse(image, patch_, Prediction(kU, kV, 2.0), options_);
  EXPECT_EQ(r.outcome, MatchOutcome::kAboveThreshold);
  EXPECT_EQ(r.status(), MatchStatus::kFailed);
  EXPECT_GT(r.normalized_ssd, options_.max_normalized_ssd);
  EXPECT_LE((r.uv_px - Eigen::Vector2d(kU, kV)).norm(), 6.0);  // the best candidate, in the ellipse
  // A wide enough ellipse finds it.
  EXPECT_TRUE(SearchEllipse(image, patch_, Prediction(kU, kV, 5.0), options_).matched());
}

TEST_F(ActiveSearch, TextureCheckSkipsLowContrastCandidates) {
  // The ellipse holds a faint copy of the patch (contrast / 5): it correlates perfectly but
  // is too flat to trust.
  cv::Mat faint_texture = texture_ * 0.2 + 100.0;
  const cv::Mat image = ToGrey(faint_texture);
  const MatchResult r = SearchEllipse(image, patch_, Prediction(kU, kV, 3.0), options_);
  EXPECT_EQ(r.outcome, MatchOutcome::kNoTexturedCandidate);
  EXPECT_EQ(r.status(), MatchStatus::kFailed);
  EXPECT_EQ(r.num_candidates, 0);
  options_.min_patch_stddev = 0.0;
  const MatchResult unchecked = SearchEllipse(image, patch_, Prediction(kU, kV, 3.0), options_);
  EXPECT_TRUE(unchecked.matched()) << ToString(unchecked.outcome);
  EXPECT_NEAR(unchecked.uv_px.x(), kU, 1.0);
}

TEST_F(ActiveSearch, FlatFeaturePatchIsNotSearched) {
  const PatchTemplate flat(cv::Mat(kPatch, kPatch, CV_8UC1, cv::Scalar(90)));
  const MatchResult r = SearchEllipse(image0_, flat, Prediction(kU, kV, 3.0), options_);
  EXPECT_EQ(r.outcome, MatchOutcome::kFlatPatch);
  EXPECT_EQ(r.status(), MatchStatus::kNotTried);
}

TEST_F(ActiveSearch, LargeEllipseIsNotTried) {
  // sigma 40 px: pi 120^2 = 45239 px^2 > 10000.
  const MatchResult r = SearchEllipse(image0_, patch_, Prediction(kU, kV, 40.0), options_);
  EXPECT_EQ(r.outcome, MatchOutcome::kEllipseTooLarge);
  EXPECT_EQ(r.status(), MatchStatus::kNotTried);
  EXPECT_EQ(r.num_candidates, 0);
  EXPECT_NEAR(r.search_area_px2, M_PI * 120.0 * 120.0, 1.0);
  EXPECT_STREQ(ToString(r.outcome), "ellipse-too-large");
  EXPECT_STREQ(ToString(r.status()), "not-tried");
}

TEST_F(ActiveSearch, AMatchPushedAgainstTheImageBorderIsNotTaken) {
  // The feature moves so that its patch centre is 0.6 px beyond the last centre whose patch
  // fits (kPatch / 2 = 5 from the left edge): the ellipse is clipped there and its best
  // candidate, a good match, sits on the border column, 0.6 px from the truth.
  const double truth_u = kPatch / 2 - 0.6;
  const cv::Mat image = Shifted(texture_, truth_u - kU, 0.0);
  const MatchResult r = SearchEllipse(image, patch_, Prediction(truth_u + 2.0, kV, 2.0), options_);
  EXPECT_EQ(r.outcome, MatchOutcome::kAtImageBorder);
  EXPECT_EQ(r.status(), MatchStatus::kNotTried);
  EXPECT_STREQ(ToString(r.outcome), "at-image-border");
  EXPECT_EQ(r.uv_px.x(), kPatch / 2);  // the clipped winner, reported for display
  // Further beyond, the border column is also a poor match: still not taken (not an attempt
  // against a feature that is only leaving the view).
  const cv::Mat farther = Shifted(texture_, (kPatch / 2 - 3.0) - kU, 0.0);
  const MatchResult poor = SearchEllipse(farther, patch_, Prediction(kPatch / 2 - 1.0, kV, 2.0), options_);
  EXPECT_EQ(poor.outcome, MatchOutcome::kAtImageBorder);
  EXPECT_GT(poor.normalized_ssd, options_.max_normalized_ssd);
  // One column inside the border the minimum is a true one, and it is taken.
  const double inside_u = kPatch / 2 + 1.0;
  const cv::Mat inside = Shifted(texture_, inside_u - kU, 0.0);
  const MatchResult ok = SearchEllipse(inside, patch_, Prediction(inside_u + 2.0, kV, 2.0), options_);
  ASSERT_TRUE(ok.matched()) << ToString(ok.outcome);
  EXPECT_NEAR(ok.uv_px.x(), inside_u, 0.1);
}

TEST_F(ActiveSearch, OutsideImageAndInvalidCovarianceAreNotTried) {
  EXPECT_EQ(SearchEllipse(image0_, patch_, Prediction(-40.0, kV, 3.0), options_).outcome,
            MatchOutcome::kOutsideImage);
  PredictedMeasurement bad = Prediction(kU, kV, 3.0);
  bad.S_px2(0, 0) = -1.0;
  EXPECT_EQ(SearchEllipse(image0_, patch_, bad, options_).outcome, MatchOutcome::kInvalidCovariance);
  bad = Prediction(NAN, kV, 3.0);
  EXPECT_EQ(SearchEllipse(image0_, patch_, bad, options_).outcome, MatchOutcome::kInvalidCovariance);
}

TEST_F(ActiveSearch, NearTheBorderOnlyWholePatchesAreCandidates) {
  // The top-left-most patch is found where it is, but on the border, where no minimum can be
  // told from a clipped one: not taken. One pixel further in it is a match.
  const cv::Mat corner_patch = CopyPatch(image0_, 5, 5, kPatch);
  const MatchResult r = SearchEllipse(image0_, PatchTemplate(corner_patch), Prediction(3.0, 3.0, 3.0), options_);
  EXPECT_EQ(r.outcome, MatchOutcome::kAtImageBorder);
  EXPECT_EQ(r.uv_px, Eigen::Vector2d(5.0, 5.0));
  const cv::Mat patch = CopyPatch(image0_, 6, 6, kPatch);
  const MatchResult inside = SearchEllipse(image0_, PatchTemplate(patch), Prediction(4.0, 4.0, 3.0), options_);
  ASSERT_TRUE(inside.matched()) << ToString(inside.outcome);
  EXPECT_NEAR(inside.uv_px.x(), 6.0, 0.5);
  EXPECT_NEAR(inside.uv_px.y(), 6.0, 0.5);
}

TEST_F(ActiveSearch, UnionOfParticleEllipses) {
  const cv::Mat image = Shifted(texture_, 9.0, 0.0);
  // Predictions along a horizontal "epipolar line", 2 px apart, sigma 1.5 px each; one absent.
  std::vector<std::optional<PredictedMeasurement>> predictions;
  for (int i = 0; i < 10; ++i) predictions.push_back(Prediction(kU + 2.0 * i, kV, 1.5));
  predictions.push_back(std::nullopt);
  const MatchResult r = SearchEllipses(image, patch_, predictions, options_);
  ASSERT_TRUE(r.matched()) << ToString(r.outcome);
  EXPECT_NEAR(r.uv_px.x(), kU + 9.0, 0.2);
  EXPECT_NEAR(r.uv_px.y(), kV, 0.2);
  // The union's area, not the sum: 10 discs of radius 4.5 overlapping along 18 px.
  EXPECT_LT(r.search_area_px2, 10 * M_PI * 4.5 * 4.5);

  options_.max_search_area_px2 = 100;
  EXPECT_EQ(SearchEllipses(image, patch_, predictions, options_).outcome, MatchOutcome::kEllipseTooLarge);
  EXPECT_EQ(SearchEllipses(image, patch_, {std::nullopt}, options_).outcome, MatchOutcome::kInvalidCovariance);
}

TEST(MatchStatus, OutcomesMapToStatuses) {
  EXPECT_EQ(StatusOf(MatchOutcome::kMatched), MatchStatus::kMatched);
  EXPECT_EQ(StatusOf(MatchOutcome::kAboveThreshold), MatchStatus::kFailed);
  EXPECT_EQ(StatusOf(MatchOutcome::kNoTexturedCandidate), MatchStatus::kFailed);
  EXPECT_EQ(StatusOf(MatchOutcome::kEllipseTooLarge), MatchStatus::kNotTried);
  EXPECT_EQ(StatusOf(MatchOutcome::kOutsideImage), MatchStatus::kNotTried);
  EXPECT_EQ(StatusOf(MatchOutcome::kInvalidCovariance), MatchStatus::kNotTried);
  EXPECT_EQ(StatusOf(MatchOutcome::kFlatPatch), MatchStatus::kNotTried);
  EXPECT_STREQ(ToString(MatchStatus::kMatched), "matched");
  EXPECT_STREQ(ToString(MatchStatus::kFailed), "failed");
}

}  // namespace
}  // namespace mimic::frontend
