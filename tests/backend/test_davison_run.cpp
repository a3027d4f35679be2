// Acceptance on real data (issue 4): the estimator over Davison's MonoSLAM sequence, frames
// 0-499, vision only, with configs/davison.yaml (PnP bootstrap on the four rectangle corners).
// There is no ground truth; the checks are against what the images themselves show:
//   - no jump of the camera over 0.1 m between frames;
//   - each known corner measured in >= 90 % of the frames where it is predicted in view;
//   - >= 20 features mapped (rays promoted to points, counted over the whole run);
//   - after frame 400, each corner's predicted pixel within 3 px of where its patch matches
//     best, by an independent NSSD search around the prediction (not the filter's match).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "backend/estimator.h"
#include "core/camera.h"
#include "core/image_folder.h"
#include "frontend/active_search.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"

namespace mimic {
namespace {

constexpr char kConfig[] = "configs/davison.yaml";  // tests run from the project root
constexpr int kFrames = 500;
constexpr double kMaxJump_m = 0.1;
constexpr double kMinMeasuredFraction = 0.9;
constexpr int kMinMappedFeatures = 20;
constexpr int kLateFrom = 400;                 // "after frame 400"
constexpr double kMaxLatePredictionError_px = 3.0;
// The independent search: the best match within this radius of the prediction.
constexpr double kCheckSearchRadius_px = 10.0;

struct KnownCount {
  int in_view = 0;
  int measured = 0;
  int failed = 0;
  int not_tried = 0;
  int late_checked = 0;
  int late_within = 0;
  double late_worst_px = 0.0;
};

TEST(DavisonRun, Frames0To499MeetTheAcceptance) {
  MIMIC_REQUIRE_DATA();
  // The config's ${MIMIC_DATA_DIR} resolves where the tests find the data.
  ::setenv("MIMIC_DATA_DIR", test::DataDir().c_str(), /*overwrite=*/0);
  const tools::AppConfig config = tools::LoadAppConfig(kConfig);
  ASSERT_TRUE(config.camera.has_value());
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(*config.camera);
  const core::ImageFolder folder =
      core::LoadImageFolder(test::DataPath("davison_testseq/frames"), config.camera->rate_hz);
  ASSERT_GE(folder.frames.size(), static_cast<size_t>(kFrames));

  // The known patches, for the independent check (ids: the estimator adds them first, in order).
  std::vector<frontend::PatchTemplate> known_patches;
  for (const auto& known : config.filter.known_features) {
    known_patches.emplace_back(cv::imread(known.patch_file, cv::IMREAD_GRAYSCALE));
  }
  const int patch_half_px = config.frontend.detection.patch_size_px / 2;

  backend::Estimator estimator(config.filter, config.frontend, *camera, config.filter.q_IS);
  std::map<int, KnownCount> known;
  std::set<int> mapped_ids;
  double max_jump_m = 0.0, total_ms = 0.0, max_ms = 0.0;
  int max_jump_frame = -1, bootstrap_frame = -1, selected = 0, matched = 0;
  Eigen::Vector3d previous_p_m = Eigen::Vector3d::Constant(std::nan(""));
  for (int k = 0; k < kFrames; ++k) {
    const core::CameraFrame frame = core::LoadCameraFrame(folder.frames[k], cv::Size(320, 240));
    const backend::FrameResult r = estimator.ProcessFrame(frame);
    ASSERT_TRUE(r.health.ok()) << "frame " << k << ": " << r.health.message;
    if (!r.bootstrapped) continue;
    if (bootstrap_frame < 0) bootstrap_frame = k;
    total_ms += r.times.total_ms();
    max_ms = std::max(max_ms, r.times.total_ms());
    if (previous_p_m.allFinite()) {
      const double jump_m = (r.p_WI_m - previous_p_m).norm();
      if (jump_m > max_jump_m) {
        max_jump_m = jump_m;
        max_jump_frame = k;
      }
    }
    previous_p_m = r.p_WI_m;
    for (const backend::FeatureReport& f : r.features) {
      if (f.status == backend::FeatureTrackStatus::kMeasured ||
          f.status == backend::FeatureTrackStatus::kFailed) {
        ++selected;
        matched += f.status == backend::FeatureTrackStatus::kMeasured ? 1 : 0;
      }
      if (!f.known) {
        if (f.status != backend::FeatureTrackStatus::kInitializing) mapped_ids.insert(f.id);
        continue;
      }
      // In view: in front of the camera with the whole patch inside the image.
      if (!camera->IsInImage(f.predicted_uv_px, patch_half_px)) continue;
      KnownCount& c = known[f.id];
      ++c.in_view;
      c.measured += f.status == backend::FeatureTrackStatus::kMeasured ? 1 : 0;
      c.failed += f.status == backend::FeatureTrackStatus::kFailed ? 1 : 0;
      c.not_tried += f.status == backend::FeatureTrackStatus::kNotTried ? 1 : 0;
      if (k <= kLateFrom) continue;
      frontend::PredictedMeasurement around;
      around.h_px = f.predicted_uv_px;
      const double sigma_px = kCheckSearchRadius_px / frontend::MatchingOptions().search_sigma;
      around.S_px2 = sigma_px * sigma_px * Eigen::Matrix2d::Identity();
      const frontend::MatchResult best =
          frontend::SearchEllipse(frame.image, known_patches.at(f.id), around, frontend::MatchingOptions());
      ++c.late_checked;
      const double error_px = best.matched() ? (best.uv_px - f.predicted_uv_px).norm() : kCheckSearchRadius_px;
      c.late_worst_px = std::max(c.late_worst_px, error_px);
      c.late_within += error_px <= kMaxLatePredictionError_px ? 1 : 0;
    }
  }
  int mapped_at_end = 0;
  for (const auto& p : estimator.MapPoints()) mapped_at_end += p.known ? 0 : 1;

  std::printf("bootstrap at frame %d; max jump %.4f m (frame %d); mean frame %.3f ms, max %.3f ms\n",
              bootstrap_frame, max_jump_m, max_jump_frame, total_ms / kFrames, max_ms);
  std::printf("features mapped: %zu over the run, %d in the map at the end; selected %d, matched %d (%.1f %%)\n",
              mapped_ids.size(), mapped_at_end, selected, matched, 100.0 * matched / std::max(selected, 1));
  for (const auto& [id, c] : known) {
    std::printf("known %d (%s): measured %d of %d in view (%.1f %%; failed %d, not tried %d); after frame %d: %d of %d within %.0f px, worst %.2f px\n",
                id, config.filter.known_features.at(id).name.c_str(), c.measured, c.in_view,
                100.0 * c.measured / std::max(c.in_view, 1), c.failed, c.not_tried, kLateFrom, c.late_within, c.late_checked,
                kMaxLatePredictionError_px, c.late_worst_px);
  }

  EXPECT_EQ(bootstrap_frame, 0) << "the PnP bootstrap should succeed on frame 0";
  EXPECT_LE(max_jump_m, kMaxJump_m) << "at frame " << max_jump_frame;
  ASSERT_EQ(known.size(), config.filter.known_features.size()) << "a known feature was never in view";
  for (const auto& [id, c] : known) {
    EXPECT_GE(c.measured, kMinMeasuredFraction * c.in_view) << "known feature " << id;
    EXPECT_EQ(c.late_within, c.late_checked) << "known feature " << id << ": worst " << c.late_worst_px << " px";
  }
  EXPECT_GE(static_cast<int>(mapped_ids.size()), kMinMappedFeatures);
}

}  // namespace
}  // namespace mimic
