// Map accuracy against points placed by hand (issue 24, item 4): the eight corners of the
// plain bright box the scenario stands on the floor (configs/scenarios/faults_clean.yaml,
// scene.boxes known_box: [0, 0.3] x [-1.5, -1.45] x [0.75, 1.0] m, the paper's Fig. 6 object).
// Their truth is those six numbers, not tools/eval/map_accuracy's ray caster. A map feature
// is taken for a corner when the pixel it was detected at (map.csv's first_uv_px) lies within
// kSelect_px of where the camera, at the true pose of that frame, sees the corner: the choice
// depends on the truth only, never on the estimate it then checks. (The bezel's outer corners
// would be hand-placed points too, but the frontend keeps its new features away from the
// known screen corners: none is detected within 28 px of them.)
//
// Measured: over faults_clean's first 14 s (looking down at the box from 11 s) one feature
// is detected at a box corner, (0.3, -1.45, 1.0), 0.94 px from its true pixel, and ends
// 0.013 m from it.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/camera.h"
#include "core/dataset.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/simulate/scenario.h"
#include "tools/teleop/pipeline.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kScenario[] = "configs/scenarios/faults_clean.yaml";
constexpr char kConfig[] = "configs/sensor_spec.yaml";
constexpr char kBox[] = "known_box";
// Looking down at the box over 11-12.6 s, then stepping around it.
constexpr double kRun_s = 14.0;
// A corner detected within this of the corner's true pixel is taken for it.
constexpr double kSelect_px = 2.0;
// At the 1-2 m the box is seen from, 1 px is 5-10 mm sideways (f = 195 px), so the selection
// alone allows up to 2 cm; the map's accuracy on these runs is a few cm
// (docs/filter.md: map 0.044 m on paper_markers, the paper's Fig. 6 object 0.07 m).
constexpr double kMaxError_m = 0.04;
// The plain box is a corner only where the floor behind it is darker: at least one of its
// top face's corners is detected.
constexpr int kMinCornersFound = 1;

std::vector<Eigen::Vector3d> BoxCorners(const simulate::BoxOptions& box) {
  EXPECT_EQ(box.yaw_rad, 0.0) << box.name << ": the corners below are those of an unturned box";
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k) {
    corners.emplace_back((k & 1) ? box.max_W_m.x() : box.min_W_m.x(), (k & 2) ? box.max_W_m.y() : box.min_W_m.y(),
                         (k & 4) ? box.max_W_m.z() : box.min_W_m.z());
  }
  return corners;
}

TEST(MapHandPlaced, FeaturesAtTheBoxCornersLieAtTheScenariosCoordinates) {
  test::ScopedTempDir dir("map_hand_placed");
  const test::ScenarioRun r = test::RunScenarioStart(kScenario, kRun_s, kConfig, dir.Join("data"));
  const simulate::Scenario& scenario = r.scenario;
  const RunFolder& run = r.run;
  const core::Dataset& dataset = r.dataset;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(scenario.camera);

  int found = 0;
  const auto box = std::find_if(scenario.scene.boxes.begin(), scenario.scene.boxes.end(),
                                [](const simulate::BoxOptions& b) { return b.name == kBox; });
  ASSERT_NE(box, scenario.scene.boxes.end());
  for (const Eigen::Vector3d& corner_W : BoxCorners(*box)) {
    const MapFeature* best = nullptr;
    double best_px = kSelect_px;
    for (const MapFeature& f : run.map) {
      if (f.known || !f.first_uv_px.allFinite()) continue;
      ASSERT_LT(static_cast<std::size_t>(f.first_frame), run.trajectory.size());
      const core::StampedPose T_WI =
          test::GroundTruthPoseAt(dataset, run.trajectory[f.first_frame].t_ns);
      Eigen::Vector2d uv_px;
      if (!camera->Project(T_WI.q_RB.conjugate() * (corner_W - T_WI.p_RB), &uv_px)) continue;
      const double d_px = (uv_px - f.first_uv_px).norm();
      if (d_px < best_px) {
        best_px = d_px;
        best = &f;
      }
    }
    if (best == nullptr) continue;
    ++found;
    const double error_m = (best->p_W_m - corner_W).norm();
    std::printf("corner (%.2f, %.2f, %.2f): feature %lld detected %.2f px from it, %.4f m off\n",
                corner_W.x(), corner_W.y(), corner_W.z(), static_cast<long long>(best->id), best_px,
                error_m);
    EXPECT_LT(error_m, kMaxError_m) << "feature " << best->id << " at the corner (" << corner_W.transpose()
                                    << "): " << best->p_W_m.transpose();
  }
  EXPECT_GE(found, kMinCornersFound);
}

}  // namespace
}  // namespace mimic::tools::teleop
