// Map accuracy against the simulator's scene (tools/eval/map_accuracy.h, mimic_eval
// --scenario): a pixel's ray from a known pose lands exactly on the surface it looks at
// (the screen plane z = 2.0); the per-feature error is the distance to that point; known
// features, features without a pixel and rays that meet nothing are counted apart; map.csv
// keeps the detection pixel and still reads files written without it; and on a short
// simulated paper_markers run the report's errors agree with the distance recomputed here.

#include <glog/logging.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/error.h"
#include "tests/backend/estimator_run.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/run_folder.h"
#include "tools/eval/evaluation.h"
#include "core/rotation.h"
#include "tools/eval/map_accuracy.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"
#include "tests/error_of.h"

namespace mimic::tools::eval {
namespace {

using test::ErrorOf;

using ::testing::HasSubstr;

constexpr char kScenario[] = "configs/scenarios/paper_markers.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kScreenZ_m = 2.0;  // the screen's plane (docs/simulator.md, "Screen")
constexpr double kPointTolerance_m = 1e-9;
constexpr double kPixelTolerance_px = 1e-6;
constexpr std::uint64_t kSeed = 1;
constexpr core::Timestamp_ns kFrame0_ns = 1'000'000'000;
constexpr core::Timestamp_ns kGroundTruthStep_ns = 5'000'000;  // 200 Hz

// The pose of I at p_WI turned by yaw about y^W (yaw 0: facing the screen, +z^W).
core::StampedPose PoseFacingScreen(core::Timestamp_ns t_ns, const Eigen::Vector3d& p_WI_m,
                                   double yaw_rad) {
  core::StampedPose pose;
  pose.t_ns = t_ns;
  pose.p_RB = p_WI_m;
  pose.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()));
  return pose;
}

// The pixel at which the camera at `T_WI` sees p_W.
Eigen::Vector2d PixelOf(const core::CameraModel& camera, const core::StampedPose& T_WI,
                        const Eigen::Vector3d& p_W_m) {
  Eigen::Vector2d uv_px;
  EXPECT_TRUE(camera.Project(T_WI.q_RB.conjugate() * (p_W_m - T_WI.p_RB), &uv_px));
  return uv_px;
}

class MapAccuracySynthetic : public ::testing::Test {
 protected:
  MapAccuracySynthetic()
      : scenario_(simulate::LoadScenario(kScenario)),
        scene_(scenario_.scene, kSeed),
        camera_(core::MakeCamera(scenario_.camera)) {}
  simulate::Scenario scenario_;
  simulate::Scene scene_;
  std::unique_ptr<core::CameraModel> camera_;
};

TEST_F(MapAccuracySynthetic, APixelRayLandsOnTheScreenPlane) {
  const core::StampedPose T_WI = PoseFacingScreen(kFrame0_ns, Eigen::Vector3d(0.1, 0.05, 0.0), 0.15);
  const Eigen::Vector3d on_screen_W_m(0.2, -0.1, kScreenZ_m);
  const std::optional<simulate::RayHit> hit =
      CastPixelRay(scene_, *camera_, T_WI, PixelOf(*camera_, T_WI, on_screen_W_m));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(scene_.surface_name(hit->surface_id), "screen");
  EXPECT_NEAR(hit->p_W_m.z(), kScreenZ_m, kPointTolerance_m);
  EXPECT_LT((hit->p_W_m - on_screen_W_m).norm(), 1e-6);
}

// The known box (paper_markers: x 0..0.3, y -1.5..-1.45, z 0.75..1.0) seen from above: a
// pixel 0.8 px beyond its top face's far right corner sees the floor behind it, 5 cm further.
// Its corner is the box's, so that is the truth; a pixel inside the top face keeps its hit.
TEST_F(MapAccuracySynthetic, ACornerOnAnOccludingContourIsTheOccludersPoint) {
  core::StampedPose T_WI;
  T_WI.t_ns = kFrame0_ns;
  T_WI.p_RB = Eigen::Vector3d(0.15, 0.0, 0.1);
  // Pitched down 55 degrees (a positive turn about x^W tilts the optical axis toward -y^W).
  T_WI.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(55.0 * core::kRadiansPerDegree, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d corner_W_m(0.0, -1.45, 1.0);
  const Eigen::Vector2d corner_px = PixelOf(*camera_, T_WI, corner_W_m);
  ASSERT_TRUE(camera_->IsInImage(corner_px, 20.0));
  // Beyond the corner: right (x^W = 0 is the box's right side as the user faces +z) and up
  // (farther along the floor).
  const Eigen::Vector2d beyond_px = corner_px + Eigen::Vector2d(0.8, -0.8);
  const std::optional<simulate::RayHit> centre = CastPixelRay(scene_, *camera_, T_WI, beyond_px);
  ASSERT_TRUE(centre.has_value());
  ASSERT_EQ(scene_.surface_name(centre->surface_id), "room.floor");
  ASSERT_GT((centre->p_W_m - corner_W_m).norm(), 0.04);
  bool boundary = false;
  const std::optional<simulate::RayHit> truth = TrueFeaturePoint(scene_, *camera_, T_WI, beyond_px, &boundary);
  ASSERT_TRUE(truth.has_value());
  EXPECT_TRUE(boundary);
  EXPECT_EQ(scene_.surface_name(truth->surface_id), "known_box.+y");
  // The contour point nearest the pixel: the corner to within the pixel's distance from it
  // (about 1.1 px there, 1 px ~ 9 mm at this range).
  EXPECT_LT((truth->p_W_m - corner_W_m).norm(), 0.01) << truth->p_W_m.transpose();

  // The screen lies on the front wall: a pixel at its edge straddles two surfaces but no
  // contour, and keeps its centre hit. The screen's left edge is at x = 0.61 + bezel 0.15.
  const core::StampedPose facing = PoseFacingScreen(kFrame0_ns, Eigen::Vector3d(0.5, 0.0, 0.0), 0.0);
  const Eigen::Vector2d edge_px = PixelOf(*camera_, facing, Eigen::Vector3d(0.76 + 0.004, 0.1, kScreenZ_m));
  const std::optional<simulate::RayHit> edge = TrueFeaturePoint(scene_, *camera_, facing, edge_px, &boundary);
  ASSERT_TRUE(edge.has_value());
  EXPECT_TRUE(boundary);
  EXPECT_LT((edge->p_W_m - CastPixelRay(scene_, *camera_, facing, edge_px)->p_W_m).norm(), kPointTolerance_m);

  const Eigen::Vector2d on_top_px = PixelOf(*camera_, T_WI, Eigen::Vector3d(0.15, -1.45, 0.87));
  const std::optional<simulate::RayHit> top = TrueFeaturePoint(scene_, *camera_, T_WI, on_top_px, &boundary);
  ASSERT_TRUE(top.has_value());
  EXPECT_FALSE(boundary);
  EXPECT_LT((top->p_W_m - CastPixelRay(scene_, *camera_, T_WI, on_top_px)->p_W_m).norm(), kPointTolerance_m);
}

TEST_F(MapAccuracySynthetic, InterpolatesThePoseBetweenSamples) {
  const core::Trajectory poses = {PoseFacingScreen(kFrame0_ns, Eigen::Vector3d(0.0, 0.0, 0.0), 0.0),
                                  PoseFacingScreen(kFrame0_ns + kGroundTruthStep_ns,
                                                   Eigen::Vector3d(0.01, 0.0, -0.02), 0.2)};
  const auto mid = core::InterpolatePose(poses, kFrame0_ns + kGroundTruthStep_ns / 4);
  ASSERT_TRUE(mid.has_value());
  EXPECT_LT((mid->p_RB - Eigen::Vector3d(0.0025, 0.0, -0.005)).norm(), 1e-12);
  EXPECT_NEAR(mid->q_RB.angularDistance(Eigen::Quaterniond::Identity()), 0.05, 1e-12);
  EXPECT_FALSE(core::InterpolatePose(poses, kFrame0_ns - 1).has_value());
  EXPECT_FALSE(core::InterpolatePose(poses, kFrame0_ns + kGroundTruthStep_ns + 1).has_value());
  EXPECT_FALSE(core::InterpolatePose({}, kFrame0_ns).has_value());
}

TEST_F(MapAccuracySynthetic, ErrorIsTheDistanceToTheTruePointAndOthersAreCountedApart) {
  // Frame 0 inside the room; frame 1 (ground truth only at its time) outside it; frame 2 after
  // the ground truth ends.
  const core::StampedPose T_WI = PoseFacingScreen(kFrame0_ns, Eigen::Vector3d(0.1, 0.05, 0.0), -0.1);
  const core::StampedPose outside = PoseFacingScreen(kFrame0_ns + kGroundTruthStep_ns,
                                                     Eigen::Vector3d(0.0, 0.0, -100.0), 0.0);
  const core::Trajectory ground_truth = {T_WI, outside};
  core::Trajectory run_trajectory = {T_WI, outside, outside};
  run_trajectory[2].t_ns = outside.t_ns + kGroundTruthStep_ns;

  const Eigen::Vector3d true_W_m(-0.3, 0.2, kScreenZ_m);
  const Eigen::Vector3d offset_W_m(0.03, 0.0, 0.04);  // 0.05 m
  std::vector<MapFeature> map(6);
  map[0].id = 0;
  map[0].known = true;  // left out
  map[1].id = 7;
  map[1].first_frame = 0;
  map[1].first_uv_px = PixelOf(*camera_, T_WI, true_W_m);
  map[1].p_W_m = true_W_m + offset_W_m;
  map[2].id = 8;  // no pixel (an old map.csv)
  map[3].id = 9;  // the ray starts outside the room
  map[3].first_frame = 1;
  map[3].first_uv_px = map[1].first_uv_px;
  map[4].id = 10;  // after the ground truth
  map[4].first_frame = 2;
  map[4].first_uv_px = map[1].first_uv_px;
  map[5] = map[1];
  map[5].id = 11;
  map[5].p_W_m = true_W_m - 2.0 * offset_W_m;  // 0.10 m

  const MapAccuracy accuracy = ComputeMapAccuracy(scene_, *camera_, ground_truth, run_trajectory, map,
                                                  core::Similarity3(), "map.csv");
  EXPECT_EQ(accuracy.features, 6u);
  EXPECT_EQ(accuracy.known_excluded, 1u);
  EXPECT_EQ(accuracy.no_pixel, 1u);
  EXPECT_EQ(accuracy.no_hit, 1u);
  EXPECT_EQ(accuracy.no_ground_truth, 1u);
  ASSERT_EQ(accuracy.points.size(), 2u);
  EXPECT_EQ(accuracy.points[0].feature_id, 7);
  EXPECT_EQ(accuracy.points[0].surface, "screen");
  EXPECT_LT((accuracy.points[0].p_true_W_m - true_W_m).norm(), 1e-6);
  EXPECT_NEAR(accuracy.points[0].error_m, 0.05, 1e-6);
  EXPECT_NEAR(accuracy.points[1].error_m, 0.10, 1e-6);
  EXPECT_EQ(accuracy.error_m.count, 2u);
  EXPECT_NEAR(accuracy.error_m.rmse, std::sqrt((0.05 * 0.05 + 0.10 * 0.10) / 2.0), 1e-6);
  EXPECT_NEAR(accuracy.error_m.max, 0.10, 1e-6);

  // An alignment moves the estimate, not the truth: a translation by -offset cancels it.
  core::Similarity3 S_RE;
  S_RE.t_RE = -offset_W_m;
  const MapAccuracy aligned = ComputeMapAccuracy(scene_, *camera_, ground_truth, run_trajectory,
                                                 {map[1]}, S_RE, "map.csv");
  ASSERT_EQ(aligned.points.size(), 1u);
  EXPECT_LT(aligned.points[0].error_m, 1e-6);

  map[1].first_frame = 3;  // not a frame of the run
  EXPECT_THAT(ErrorOf([&] {
                ComputeMapAccuracy(scene_, *camera_, ground_truth, run_trajectory, map,
                                   core::Similarity3(), "run/map.csv");
              }),
              AllOf(HasSubstr("run/map.csv"), HasSubstr("feature 7"), HasSubstr("first_frame 3")));
}

TEST(MapCsv, KeepsTheDetectionPixelAndReadsFilesWithoutIt) {
  test::ScopedTempDir dir("map_csv_pixel");
  const std::string path = dir.Join("map.csv");
  MapFeature known;
  known.id = 1;
  known.known = true;
  MapFeature detected;
  detected.id = 2;
  detected.first_frame = 4;
  detected.promoted_frame = 9;
  detected.first_uv_px = Eigen::Vector2d(123.0, 45.5);
  WriteMapCsv(path, {known, detected});
  const std::vector<MapFeature> read = ReadMapCsv(path);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_TRUE(std::isnan(read[0].first_uv_px.x()) && std::isnan(read[0].first_uv_px.y()));
  EXPECT_EQ(read[1].first_uv_px, detected.first_uv_px);

  {
    std::ofstream old(path);  // 20 columns, as written before u0, v0
    old << "#feature_id,...,tag\n2,0.5,0,1,1,0,0,0,1,0,0,0,1,0,4,9,0,0,0,box\n";
  }
  const std::vector<MapFeature> old_read = ReadMapCsv(path);
  ASSERT_EQ(old_read.size(), 1u);
  EXPECT_EQ(old_read[0].tag, "box");
  EXPECT_TRUE(std::isnan(old_read[0].first_uv_px.x()));
  {
    std::ofstream bad(path);
    bad << "#...\n2,0.5,0,1,1,0,0,0,1,0,0,0,1,0,4,9,0,0,0,box,7\n";
  }
  EXPECT_THAT(ErrorOf([&] { ReadMapCsv(path); }), HasSubstr("expected 22"));
}

// Writes `from_path`'s text to `to_path` (which may be the same file) with its first `text`
// replaced by `replacement`; false (nothing written) when `text` is not in it.
bool WriteWithReplaced(const std::string& from_path, const std::string& text,
                       const std::string& replacement, const std::string& to_path) {
  std::string content;
  {
    std::ifstream in(from_path);
    content.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t at = content.find(text);
  if (at == std::string::npos) return false;
  content.replace(at, text.size(), replacement);
  std::ofstream(to_path, std::ios::trunc) << content;
  return true;
}

// paper_markers cut short: the user looks left and right after the bootstrap, so features are
// detected and promoted; the run goes through mimic_teleop's pipeline and its run folder.
constexpr double kShortRun_s = 12.0;
constexpr int kCheckedFeatures = 5;

TEST(MapAccuracyRun, ShortPaperMarkersRunAgreesWithTheTruthRecomputedHere) {
  test::ScopedTempDir dir("map_accuracy_run");
  simulate::Scenario scenario = simulate::LoadScenario(kScenario);
  scenario.duration_s = kShortRun_s;
  const std::string dataset_dir = test::SimulateInto(scenario, dir.Join("data"));
  const std::string run_dir = test::TeleopInto(dataset_dir, kConfig, dir.Join("run"));

  EvalOptions options;
  options.run_dir = run_dir;
  options.dataset_dir = dataset_dir;
  const EvalReport without = Evaluate(options);
  EXPECT_FALSE(without.map_accuracy.has_value());
  options.scenario_file = kScenario;
  const EvalReport report = Evaluate(options);
  ASSERT_TRUE(report.map_accuracy.has_value());
  const MapAccuracy& accuracy = *report.map_accuracy;

  const RunFolder run = ReadRunFolder(run_dir);
  std::size_t known = 0;
  for (const MapFeature& f : run.map) {
    known += f.known ? 1 : 0;
    EXPECT_EQ(f.known, !f.first_uv_px.allFinite()) << "feature " << f.id;
  }
  EXPECT_GT(known, 0u);
  EXPECT_EQ(accuracy.features, run.map.size());
  EXPECT_EQ(accuracy.known_excluded, known);
  EXPECT_EQ(accuracy.no_pixel, 0u);
  EXPECT_EQ(accuracy.no_ground_truth, 0u);
  EXPECT_EQ(accuracy.no_hit, 0u);  // inside the closed room every ray meets a surface
  ASSERT_GE(accuracy.points.size(), static_cast<std::size_t>(kCheckedFeatures));
  EXPECT_EQ(accuracy.points.size() + known, run.map.size());
  EXPECT_TRUE(std::isfinite(accuracy.error_m.rmse));
  LOG(INFO) << "short paper_markers: map rmse " << accuracy.error_m.rmse << " m over "
            << accuracy.error_m.count << " features, max " << accuracy.error_m.max << " m";

  // Recomputed independently: the frame's time from the dataset's camera stream, the truth
  // interpolated as the estimator tests do, the pixel ray through the scenario's camera.
  const core::Dataset dataset = core::LoadDataset(dataset_dir);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(scenario.camera);
  const simulate::Scene scene(scenario.scene, scenario.seed);
  for (int i = 0; i < kCheckedFeatures; ++i) {
    const MapPointError& point = accuracy.points[static_cast<std::size_t>(i)];
    const MapFeature* feature = nullptr;
    for (const MapFeature& f : run.map) {
      if (f.id == point.feature_id) feature = &f;
    }
    ASSERT_NE(feature, nullptr);
    EXPECT_FALSE(feature->known);
    const core::StampedPose truth = test::GroundTruthAt(
        dataset, dataset.frames.at(static_cast<std::size_t>(feature->first_frame)).t_ns);
    const Eigen::Vector3d direction_W = truth.q_RB * camera->Unproject(feature->first_uv_px);
    const std::optional<simulate::RayHit> hit = scene.CastRay(truth.p_RB, direction_W);
    ASSERT_TRUE(hit.has_value());
    EXPECT_LT((hit->p_W_m - point.p_true_W_m).norm(), 1e-9) << "feature " << point.feature_id;
    EXPECT_NEAR((feature->p_W_m - hit->p_W_m).norm(), point.error_m, 1e-9);
    // The true point projects back onto the detection pixel from the true pose.
    Eigen::Vector2d uv_px;
    ASSERT_TRUE(camera->Project(truth.q_RB.conjugate() * (hit->p_W_m - truth.p_RB), &uv_px));
    EXPECT_LT((uv_px - feature->first_uv_px).norm(), kPixelTolerance_px);
  }

  // A recorded calibration that is not the rendering's (a fault scenario's camera_focal_scale)
  // leaves the truth where the pixels show it: the rays go through the scenario's camera.
  const std::string sensor_yaml = dataset_dir + "/mav0/cam0/sensor.yaml";
  ASSERT_TRUE(WriteWithReplaced(sensor_yaml, "intrinsics: [195.0, 195.0,",
                                "intrinsics: [204.75, 204.75,", sensor_yaml));  // x 1.05
  ASSERT_DOUBLE_EQ(core::LoadDataset(dataset_dir).camera.fu_px, 204.75);
  const EvalReport miscalibrated = Evaluate(options);
  ASSERT_TRUE(miscalibrated.map_accuracy.has_value());
  ASSERT_EQ(miscalibrated.map_accuracy->points.size(), accuracy.points.size());
  for (std::size_t i = 0; i < accuracy.points.size(); ++i) {
    EXPECT_LT((miscalibrated.map_accuracy->points[i].p_true_W_m - accuracy.points[i].p_true_W_m).norm(),
              kPointTolerance_m)
        << "feature " << accuracy.points[i].feature_id;
  }

  options.scenario_file = dir.Join("missing.yaml");
  EXPECT_THAT(ErrorOf([&] { Evaluate(options); }),
              AllOf(HasSubstr("--scenario"), HasSubstr("missing.yaml")));
  // A scenario whose camera is not the dataset's is refused, naming the flag and the sizes.
  options.scenario_file = dir.Join("other_camera.yaml");
  ASSERT_TRUE(WriteWithReplaced(kScenario, "resolution: [320, 240]", "resolution: [640, 480]",
                                options.scenario_file));
  EXPECT_THAT(ErrorOf([&] { Evaluate(options); }),
              AllOf(HasSubstr("--scenario"), HasSubstr("other_camera.yaml"), HasSubstr("640x480"),
                    HasSubstr("320x240")));
}

}  // namespace
}  // namespace mimic::tools::eval
