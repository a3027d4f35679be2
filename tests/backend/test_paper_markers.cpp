// paper_markers (the paper's Sec. IV.B, Figs. 5-6), the whole simulated run: the user walks
// to three floor markers and the known object lies on the floor. The acceptance: the
// horizontal error at each marker event at most 0.05 m (the paper: 0.09, 0.15, 0.38 m), the
// known object's feature within 0.05 m of truth (the paper: about 0.1 m), no divergence.
// Figures as mimic_eval computes them (tools/eval), from the estimator's own output.
//
// The bug class this run must catch: an estimator that is wrong as a whole over a long run (an
// innovation of the wrong sign, a wrong motion-model or measurement Jacobian, a broken map
// initialization), which takes the worst frame far past 0.15 m and the markers past 0.05 m.
// The bounds are the acceptance (markers) and a "no divergence" margin of about twice
// the clean worst frame (0.067 m, issue 24's measurement; one seed, its spread not measured).
// It cannot see the accelerometer bias dropped from the measurement prediction: this scene's
// bias (0.05 m/s², configs/scenarios/paper_markers.yaml) moves the worst frame only from
// 0.067 to 0.070 m (issue 24), inside the noise; the unit test
// EkfUpdateByHand.TheAccelerometerPredictionIncludesTheBias catches that one
// (scripts/mutation.sh, docs/testing.md).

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
