// The estimator facade end to end on a short simulated paper_markers run: bootstrap on the
// screen corners from the assumed start pose, then the first head turn (look left), with
// vision, orientation sensor and accelerometer. Asserts the estimate against ground truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "backend/estimator.h"
#include "core/camera.h"
#include "core/dataset.h"
#include "core/sensor_stream.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

namespace mimic {
namespace {

constexpr char kScenario[] = "configs/scenarios/paper_markers.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kDuration_s = 5.0;          // standing (0-3 s), then turning left (3-5.5 s)
constexpr double kMaxPositionError_m = 0.06;   // measured 0.033 m
constexpr double kMaxOrientationError_rad = 0.05;  // measured 0.035 rad; 0.057 with alignment_window_s 0

// The ground-truth pose nearest in time (ground truth is at 200 Hz, frames at 30 Hz).
const core::StampedPose& GroundTruthAt(const core::Dataset& dataset, core::Timestamp_ns t_ns) {
  const auto it = std::lower_bound(
      dataset.ground_truth.begin(), dataset.ground_truth.end(), t_ns,
      [](const core::EurocGroundTruthSample& s, core::Timestamp_ns t) { return s.pose.t_ns < t; });
  return (it == dataset.ground_truth.end() ? dataset.ground_truth.back() : *it).pose;
}

TEST(Estimator, TracksTheStartOfPaperMarkersWithinBounds) {
  tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
  scenario.duration_s = kDuration_s;
  scenario.markers.events.clear();  // their frames lie beyond the shortened duration
  test::ScopedTempDir temp("estimator_paper_markers");
  tools::simulate::WriteSimulatedDataset(scenario, scenario.seed, temp.Join("data"));
  const core::Dataset dataset = core::LoadDataset(temp.Join("data"));
  ASSERT_TRUE(dataset.has_ground_truth());

  const tools::AppConfig config = tools::LoadAppConfig(kConfig);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(dataset.camera);
  backend::Estimator estimator(config.filter, config.frontend, *camera, config.filter.q_IS);
  core::SensorStream stream = core::SensorStream::FromDataset(dataset);

  core::SensorSample sample;
  int frames = 0, frames_with_known_measured = 0;
  double max_position_error_m = 0.0, max_orientation_error_rad = 0.0;
  while (stream.Next(&sample)) {
    const auto result = estimator.AddSample(sample);
    if (!result) continue;
    ++frames;
    ASSERT_TRUE(result->health.ok()) << "frame " << frames << ": " << result->health.message;
    const core::StampedPose& truth = GroundTruthAt(dataset, result->t_ns);
    max_position_error_m = std::max(max_position_error_m, (result->p_WI_m - truth.p_RB).norm());
    max_orientation_error_rad =
        std::max(max_orientation_error_rad, result->q_WI.angularDistance(truth.q_RB));
    const bool known_measured = std::any_of(
        result->features.begin(), result->features.end(), [](const backend::FeatureReport& f) {
          return f.known && f.status == backend::FeatureTrackStatus::kMeasured;
        });
    frames_with_known_measured += known_measured ? 1 : 0;
  }
  EXPECT_EQ(frames, static_cast<int>(dataset.frames.size()));
  EXPECT_LT(max_position_error_m, kMaxPositionError_m);
  EXPECT_LT(max_orientation_error_rad, kMaxOrientationError_rad);
  // The screen stays in view while standing: its corners are found in most of those frames.
  EXPECT_GT(frames_with_known_measured, frames / 2);
  EXPECT_EQ(estimator.rejected_updates(), 0);
  // The map grew beyond the four known corners.
  EXPECT_GT(estimator.MapPoints().size(), config.filter.known_features.size());
}

}  // namespace
}  // namespace mimic
