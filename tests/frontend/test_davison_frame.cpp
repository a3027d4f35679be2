// The frontend on real images: Davison's MonoSLAM test sequence (../shared/data).

#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "frontend/active_search.h"
#include "frontend/corner_detector.h"
#include "tests/test_data.h"

namespace mimic::frontend {
namespace {

cv::Mat ReadGrey(const std::string& relative) {
  const std::string path = test::DataPath(relative);
  cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) ADD_FAILURE() << "cannot read " << path;
  return image;
}

std::string Frame(int k) {
  char name[64];
  std::snprintf(name, sizeof name, "davison_testseq/frames/rawoutput%04d.pgm", k);
  return name;
}

// Where the known patches correlate best in frame 0 (data/README.md).
const std::vector<Eigen::Vector2d> kKnownInFrame0 = {{120, 112}, {178, 111}, {120, 153}, {179, 153}};

PredictedMeasurement Around(const Eigen::Vector2d& uv, double sigma_px) {
  PredictedMeasurement p;
  p.h_px = uv;
  p.S_px2 = Eigen::Matrix2d::Identity() * sigma_px * sigma_px;
  return p;
}

TEST(DavisonFrame0, KnownPatchesMatchWhereTheReadmeSays) {
  MIMIC_REQUIRE_DATA();
  const cv::Mat frame0 = ReadGrey(Frame(0));
  ASSERT_EQ(frame0.size(), cv::Size(320, 240));
  const MatchingOptions options;
  for (int i = 0; i < 4; ++i) {
    const cv::Mat patch = ReadGrey("davison_testseq/known_patch" + std::to_string(i) + ".pgm");
    ASSERT_EQ(patch.size(), cv::Size(11, 11));
    // A generous ellipse: sigma 10 px, searched out to 30 px.
    const MatchResult r = SearchEllipse(frame0, PatchTemplate(patch), Around(kKnownInFrame0[i], 10.0), options);
    ASSERT_TRUE(r.matched()) << "patch " << i << ": " << ToString(r.outcome);
    EXPECT_LT((r.uv_px - kKnownInFrame0[i]).norm(), 2.0) << "patch " << i << " at " << r.uv_px.transpose();
    EXPECT_LT(r.normalized_ssd, 0.1);
    std::printf("known_patch%d: (%.2f, %.2f), NSSD %.4f, %d candidates\n", i, r.uv_px.x(), r.uv_px.y(),
                r.normalized_ssd, r.num_candidates);
  }
}

TEST(DavisonFrame0, DetectedFeatureIsTrackedIntoTheNextFrames) {
  MIMIC_REQUIRE_DATA();
  const cv::Mat frame0 = ReadGrey(Frame(0));
  FeatureDetector detector{DetectionOptions()};
  const DetectionResult detection = detector.Detect(frame0, kKnownInFrame0);
  ASSERT_TRUE(detection.detected()) << ToString(detection.outcome);
  EXPECT_TRUE(IsBoxFree(detection.box_px, kKnownInFrame0, DetectionOptions().feature_separation_px));
  const PatchTemplate patch(detection.corner.patch);
  // The hand-held camera moves a few pixels per frame: follow the feature for 5 frames,
  // predicting it where it was last seen.
  Eigen::Vector2d uv = detection.corner.uv_px;
  for (int k = 1; k <= 5; ++k) {
    const MatchResult r = SearchEllipse(ReadGrey(Frame(k)), patch, Around(uv, 4.0), MatchingOptions());
    ASSERT_TRUE(r.matched()) << "frame " << k << ": " << ToString(r.outcome);
    EXPECT_LT((r.uv_px - uv).norm(), 6.0);
    uv = r.uv_px;
  }
}

}  // namespace
}  // namespace mimic::frontend
