// The estimator facade end to end on a short simulated paper_markers run: bootstrap on the
// screen corners from the assumed start pose, then the first head turn (look left), with
// vision, orientation sensor and accelerometer. Asserts the estimate against ground truth.
//
// The bug class this run must catch: a start that is wrong, in what the first seconds set up
// for the rest of the run: the bootstrap and the first updates (an innovation of the wrong
// sign, innovation-sign), and the orientation sensor's reference R^WO (orientation-reference-
// inverted: readings taken into W by R^OW, 60 deg of yaw off at this scene's 30 deg offset).
// Both are in tests/mutation/mutations.tsv; figures in docs/testing.md. R^WO from the window's
// last reading instead of its mean (1 deg of yaw noise) is not caught, nor need it be: the
// alignment state (initial_sigma_alignment_rad) re-estimates R^WO from vision afterwards
// (planted: 0.020 m, 0.0073 rad).
// The bounds, from the geometry and the noise (f = 195 px; σ = 0.35 px, the matching error of
// these renderings, test_pipeline_consistency.cpp):
//   - position 0.05 m: standing, the four known corners 2 m away fix a frame's pose to about
//     8 mm (test_paper_rapid.cpp, kVisionOnlyMaxBeforeShake_m); at the end of the turn (35 deg
//     left) the screen's far corners are 52 deg off the axis, outside the 40 deg half-field,
//     and the two that stay, 0.91 m apart 2.1 m away, fix the depth to Z² σ / (f · 0.45 m) / √2
//     = 12 mm per frame (laterally the mapped features and the accelerometer hold it): 0.037 m
//     at 3 σ, under 0.05 m.
//   - orientation 0.0175 rad (1 deg): one raw reading of the orientation sensor (Table I: 1 deg
//     of yaw rms). Vision alone fixes the orientation to σ / f · 3.3 (the lateral-yaw
//     ambiguity) / √2 corners = 4 mrad per frame, 0.013 rad at 3 σ; a fused estimate
//     worse than a single sensor reading is wrong.
// Measured 2026-12-22 (seed 1): 0.023 m and 0.0095 rad.

#include <glog/logging.h>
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
constexpr double kMaxPositionError_m = 0.05;
constexpr double kMaxOrientationError_rad = 0.0175;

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
  LOG(INFO) << "worst frame: " << max_position_error_m << " m, " << max_orientation_error_rad << " rad";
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
