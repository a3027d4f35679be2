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
#include "tests/backend/estimator_run.h"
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

TEST(Estimator, TracksTheStartOfPaperMarkersWithinBounds) {
  tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
  scenario.duration_s = kDuration_s;
  scenario.markers.events.clear();  // their frames lie beyond the shortened duration
  test::ScopedTempDir temp("estimator_paper_markers");
  tools::simulate::WriteSimulatedDataset(scenario, scenario.seed, temp.Join("data"));
  const core::Dataset dataset = core::LoadDataset(temp.Join("data"));
  ASSERT_TRUE(dataset.has_ground_truth());

  const tools::AppConfig config = tools::LoadAppConfig(kConfig);
  const test::EstimatorRun run = test::RunEstimator(dataset, config.filter, config.frontend);
  const int frames = static_cast<int>(run.frames.size());
  int frames_with_known_measured = 0;
  for (const test::FrameError& f : run.frames) {
    ASSERT_TRUE(f.healthy) << "frame at " << f.t_ns << " ns unhealthy";
    frames_with_known_measured += f.known_measured ? 1 : 0;
  }
  const double max_position_error_m = run.MaxPositionError_m(0, dataset.frames.back().t_ns);
  const double max_orientation_error_rad = run.MaxOrientationError_rad(0, dataset.frames.back().t_ns);
  EXPECT_EQ(frames, static_cast<int>(dataset.frames.size()));
  EXPECT_LT(max_position_error_m, kMaxPositionError_m);
  EXPECT_LT(max_orientation_error_rad, kMaxOrientationError_rad);
  // The screen stays in view while standing: its corners are found in most of those frames.
  EXPECT_GT(frames_with_known_measured, frames / 2);
  EXPECT_EQ(run.rejected_updates, 0);
  // The map grew beyond the four known corners.
  EXPECT_GT(run.map_points, static_cast<int>(config.filter.known_features.size()));
}

}  // namespace
}  // namespace mimic
