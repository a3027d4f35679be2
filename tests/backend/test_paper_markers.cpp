// paper_markers (the paper's Sec. IV.B, Figs. 5-6), the whole simulated run: the user walks
// to three floor markers and the known object lies on the floor. The acceptance: the
// horizontal error at each marker event at most 0.05 m (the paper: 0.09, 0.15, 0.38 m), the
// known object's feature within 0.05 m of truth (the paper: about 0.1 m), no divergence.
// Figures as mimic_eval computes them (tools/eval), from the estimator's own output.
//
// The bug class this run must catch: an estimator that is wrong as a whole over a long run,
// what shows only when the pose is carried for a minute through a map the filter built itself:
// a wrong motion-model Jacobian (flipped-f-block), an innovation of the wrong sign
// (innovation-sign); tests/mutation/mutations.tsv, figures in docs/testing.md. Not caught: a
// new ray initialized without its correlation to the pose (planted, the worst frame 0.065 m):
// when a ray is born the known corners hold the pose's covariance far below the ray's own, so
// the missing correlation hardly changes the run; it is a gap for a unit test.
// The bounds, from the geometry and the pixel noise (f = 195 px; σ = 0.35 px, the matching
// error of these renderings, test_pipeline_consistency.cpp):
//   - each marker 0.05 m (the acceptance). At each marker event the interface faces
//     the screen, from 2.5, 2 and 4 m, and its horizontal error is mostly the depth error from
//     the four known corners: Z² σ / (f r) / √4 per frame (r = 0.76 m, the corners' distance
//     from the screen's centre), 5 mm at 2 m and 19 mm at 4 m; plus the matching's pull of each
//     corner toward the dark screen, 0.1-0.15 px, which shrinks the screen's image (r f / Z =
//     37 px at 4 m) and lengthens Z by Z · 0.15 / 37 = 16 mm at 4 m. 0.035 m at marker 3.
//   - the known object's feature 0.05 m (the acceptance): the box corner is mapped from
//     about 1.7 m with the 0.5 m of parallax the walk around it gives, Z² σ / (f b) = 10 mm
//     per view pair, plus the pose's own error there (the markers' 0.01-0.03 m).
//   - the worst frame 0.15 m, "no divergence", as lost is defined in test_paper_rapid.cpp:
//     0.15 m at the room's 2-3 m is 0.05-0.075 rad of view, 10-15 px at f = 195 px, beyond the
//     search regions the filter opens (3 σ of its 1 px noise plus the pose's uncertainty):
//     features are no longer found where predicted.
// Measured 2026-12-22 (seed 1): markers 0.016, 0.012, 0.038 m, the object 0.038 m, the worst
// frame 0.067 m.
// It cannot see the accelerometer bias dropped from the prediction (accel-bias-dropped):
// vision updates every 1/30 s, over which an unmodelled bias of this scene's 0.07 m/s² moves
// the pose by 0.5 b dt² = 0.04 mm; the run with a covered lens in test_accel_bias_outage.cpp
// catches it, and so do the unit tests EkfUpdateByHand and AccelerationMeasurement.

#include <glog/logging.h>
#include <gtest/gtest.h>

#include "core/dataset.h"
#include "core/dataset_layout.h"
#include "tests/backend/estimator_run.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/common/run_folder.h"
#include "tools/eval/known_objects.h"
#include "tools/eval/marker_table.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

namespace mimic {
namespace {

constexpr char kScenario[] = "configs/scenarios/paper_markers.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kMaxMarkerError_m = 0.05;
constexpr double kMaxObjectError_m = 0.05;
constexpr double kMaxPositionError_m = 0.15;  // "no divergence": the worst frame of the run
constexpr core::Timestamp_ns kMarkerTolerance_ns = 50000000;  // mimic_eval's default 0.05 s
constexpr size_t kMarkerEvents = 3;

TEST(PaperMarkers, MarkersAndTheKnownObjectWithin5cm) {
  const tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
  test::ScopedTempDir temp("paper_markers");
  tools::simulate::WriteSimulatedDataset(scenario, scenario.seed, temp.Join("data"));
  const core::Dataset dataset = core::LoadDataset(temp.Join("data"));
  ASSERT_EQ(dataset.marker_events.size(), kMarkerEvents);
  ASSERT_EQ(dataset.markers.objects.size(), 1u);

  const tools::AppConfig config = tools::LoadAppConfig(kConfig);
  const test::EstimatorRun run = test::RunEstimator(dataset, config.filter, config.frontend);
  ASSERT_EQ(run.frames.size(), dataset.frames.size());
  for (const test::FrameError& f : run.frames) ASSERT_TRUE(f.healthy) << "frame at " << f.t_ns;
  const double worst_m = run.MaxPositionError_m(0, dataset.frames.back().t_ns);
  LOG(INFO) << "worst position error over the run: " << worst_m << " m";
  EXPECT_LT(worst_m, kMaxPositionError_m);

  const tools::eval::MarkerTable markers = tools::eval::ComputeMarkerTable(
      dataset.marker_events, dataset.markers, run.trajectory, kMarkerTolerance_ns,
      core::DatasetLayout(dataset.root).MarkerEventsCsv());
  ASSERT_EQ(markers.rows.size(), kMarkerEvents);
  for (const tools::eval::MarkerRow& row : markers.rows) {
    ASSERT_TRUE(row.has_estimate) << "marker " << row.marker_id;
    LOG(INFO) << "marker " << row.marker_id << ": horizontal error " << row.horizontal_error_m << " m";
    EXPECT_LE(row.horizontal_error_m, kMaxMarkerError_m) << "marker " << row.marker_id;
  }

  std::vector<tools::MapFeature> map;
  for (const backend::MapPointReport& p : run.map) {
    tools::MapFeature f;
    f.id = p.id;
    f.p_W_m = p.p_W_m;
    f.P_p_W_m2 = p.P_p_W_m2;
    f.known = p.known;
    f.tag = p.tag;
    map.push_back(f);
  }
  const std::vector<tools::eval::KnownObjectRow> objects = tools::eval::ComputeKnownObjects(
      dataset.markers.objects, map, core::Similarity3(), tools::eval::KnownObjectOptions());
  ASSERT_EQ(objects.size(), 1u);
  ASSERT_GE(objects[0].feature_id, 0) << "no map feature near the known object";
  LOG(INFO) << "known object: feature " << objects[0].feature_id << ", error "
            << objects[0].error_final_m << " m";
  EXPECT_LE(objects[0].error_final_m, kMaxObjectError_m);
}

}  // namespace
}  // namespace mimic
