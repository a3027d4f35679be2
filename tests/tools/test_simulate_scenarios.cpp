// The scenarios of configs/scenarios/ do what the paper's experiments need (issue 3, item 5):
// each starts at W's origin, the screen's corners are configs/paper.yaml's known features,
// paper_markers stands on the markers at Table II's frames with the known object in view over
// frames ~380-680, paper_rapid shakes and blurs between frames 40 and 60, paper_robot moves as
// Figs. 9-10, and map_growth brings at least 120 distinct corners into view.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <set>
#include <tuple>

#include "core/camera.h"
#include "tools/common/app_config.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/random.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {
namespace {

const char* const kScenarios[] = {"paper_markers", "paper_rapid", "paper_robot", "map_growth"};

std::string PathOf(const std::string& name) { return "configs/scenarios/" + name + ".yaml"; }

double FrameTime_s(const Scenario& s, int frame) {
  return core::NanosecondsToSeconds(SampleTime_ns(frame, s.camera.rate_hz));
}

TEST(SimulateScenarios, EachStartsAtTheOriginFacingTheScreenWithThePapersScreen) {
  const AppConfig paper = LoadAppConfig("configs/paper.yaml");
  for (const char* name : kScenarios) {
    SCOPED_TRACE(name);
    const Scenario s = LoadScenario(PathOf(name));
    const MotionModel motion(s.motion);
    const InterfaceState start = motion.StateAt(0.0);
    EXPECT_LT(start.p_WI_m.norm(), 1e-12);
    EXPECT_TRUE(start.R_WI.isIdentity(1e-12));
    EXPECT_EQ(s.camera.width_px, 320);
    EXPECT_EQ(s.camera.height_px, 240);
    EXPECT_DOUBLE_EQ(s.camera.rate_hz, 30.0);
    EXPECT_DOUBLE_EQ(s.scene.room.min_W_m.y(), -1.5);  // the floor
    const Scene scene(s.scene, s.seed);
    const std::vector<Eigen::Vector3d> corners = scene.ScreenCorners_W();
    ASSERT_EQ(paper.filter.known_features.size(), corners.size());
    for (size_t i = 0; i < corners.size(); ++i) {
      EXPECT_TRUE(corners[i].isApprox(paper.filter.known_features[i].p_W_m, 1e-12))
          << paper.filter.known_features[i].name;
    }
  }
}

// Issue 22: turned_away is faults_clean 5 s later, after 3 s facing the back wall and a 2 s
// turn to the screen; the same scene, so its run compares with faults_clean's.
TEST(SimulateScenarios, TurnedAwayIsFaultsCleanFiveSecondsLaterAfterATurn) {
  const Scenario away = LoadScenario(PathOf("turned_away"));
  const Scenario clean = LoadScenario(PathOf("faults_clean"));
  const MotionModel away_motion(away.motion), clean_motion(clean.motion);
  const InterfaceState start = away_motion.StateAt(0.0);
  EXPECT_LT((start.p_WI_m - Eigen::Vector3d(0.4, 0.0, 0.0)).norm(), 1e-12);  // the right shoulder, turned
  EXPECT_LT(start.R_WI(2, 2), -1.0 + 1e-12) << "facing -z^W, away from the screen";
  EXPECT_LT(away_motion.StateAt(3.0).R_WI(2, 2), -1.0 + 1e-12);
  // Exactly faults_clean's motion while standing and looking around (to 12.6 s there); once it
  // walks, the gait's sideways sway (0.9 Hz, a function of absolute time) is 4.5 cycles later,
  // mirrored (as is the roll that goes with it): each at most twice its amplitude off.
  const double walk_start_s = 12.6;
  const double max_sway_offset_m = 2.0 * clean.motion.gait.sway_amplitude_m;
  const double max_roll_offset_rad = 2.0 * clean.motion.gait.roll_amplitude_rad;
  for (double t_s = 0.0; t_s <= clean.duration_s; t_s += 0.25) {
    const InterfaceState a = away_motion.StateAt(t_s + 5.0);
    const InterfaceState c = clean_motion.StateAt(t_s);
    if (t_s <= walk_start_s) {
      EXPECT_LT((a.p_WI_m - c.p_WI_m).norm(), 1e-9) << t_s;
      EXPECT_TRUE(a.R_WI.isApprox(c.R_WI, 1e-9)) << t_s;
    } else {
      EXPECT_LT((a.p_WI_m - c.p_WI_m).norm(), max_sway_offset_m + 1e-9) << t_s;
      EXPECT_LT(Eigen::AngleAxisd(a.R_WI * c.R_WI.transpose()).angle(), max_roll_offset_rad + 1e-9) << t_s;
    }
  }
  EXPECT_DOUBLE_EQ(away.duration_s, clean.duration_s + 5.0);
  EXPECT_EQ(away.seed, clean.seed);  // the same textures
}

TEST(SimulateScenarios, PaperMarkersStandsOnTheMarkersOfTableII) {
  const Scenario s = LoadScenario(PathOf("paper_markers"));
  const MotionModel motion(s.motion);
  const std::tuple<int, double, double> table_ii[] = {{1550, -1.0, -0.5}, {1700, 0.0, 0.0}, {1850, 0.0, -2.0}};
  ASSERT_EQ(s.markers.events.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const auto [frame, x, z] = table_ii[i];
    EXPECT_EQ(s.markers.events[i].frame, frame);
    const InterfaceState state = motion.StateAt(FrameTime_s(s, frame));
    EXPECT_NEAR(state.p_WI_m.x(), x, 1e-6) << "frame " << frame;
    EXPECT_NEAR(state.p_WI_m.z(), z, 1e-6) << "frame " << frame;
    EXPECT_LT(state.v_W_mps.norm(), 1e-6) << "the user stands still on the marker";
    const core::FloorMarker* marker = s.markers.map.FindMarker(s.markers.events[i].marker_id);
    ASSERT_NE(marker, nullptr);
    EXPECT_DOUBLE_EQ(marker->x_W_m, x);
    EXPECT_DOUBLE_EQ(marker->z_W_m, z);
  }
  EXPECT_GE(SampleTimes_ns(s.camera.rate_hz, s.duration_s).size(), 1851u);
}

// The known object (the box corner of Fig. 6) is in the image and unoccluded.
bool ObjectInView(const Scene& scene, const core::CameraModel& camera, const Pose& pose,
                  const Eigen::Vector3d& p_W) {
  Eigen::Vector2d uv;
  if (!camera.Project(pose.R_WI.transpose() * (p_W - pose.p_WI_m), &uv) || !camera.IsInImage(uv, 8.0)) return false;
  // Unoccluded: the ray toward the point meets nothing before it (the corner lies on the box's
  // edges, so the ray may graze past it onto the floor behind).
  const std::optional<RayHit> hit = scene.CastRay(pose.p_WI_m, p_W - pose.p_WI_m);
  return hit && hit->t >= 1.0 - 1e-9;
}

TEST(SimulateScenarios, PaperMarkersShowsTheKnownObjectOverFrames380To680) {
  const Scenario s = LoadScenario(PathOf("paper_markers"));
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Scene scene(s.scene, s.seed);
  const MotionModel motion(s.motion);
  ASSERT_EQ(s.markers.map.objects.size(), 1u);
  const Eigen::Vector3d object = s.markers.map.objects[0].p_W_m;
  EXPECT_TRUE(object.isApprox(Eigen::Vector3d(0.0, -1.45, 1.0)));
  int in_view = 0, frames = 0;
  for (int k = 385; k <= 675; ++k, ++frames) {
    if (ObjectInView(scene, *camera, motion.PoseAt(FrameTime_s(s, k)), object)) ++in_view;
  }
  EXPECT_EQ(in_view, frames);
  // ... and it is the far right corner of the box's top: the top just inside it, the floor
  // just beyond.
  EXPECT_EQ(scene.CastRay(Eigen::Vector3d::Zero(), object + Eigen::Vector3d(0.01, -0.001, -0.01)).value().surface_id,
            scene.SurfaceId("known_box.+y"));
  EXPECT_EQ(scene.CastRay(Eigen::Vector3d::Zero(), object + Eigen::Vector3d(0.01, -0.05, 0.1)).value().surface_id,
            scene.SurfaceId("room.floor"));
  // Not in view while the user faces the screen at the start.
  EXPECT_FALSE(ObjectInView(scene, *camera, motion.PoseAt(0.0), object));
}

// Mean absolute Laplacian: a sharpness measure.
double Sharpness(const cv::Mat& image) {
  cv::Mat laplacian;
  cv::Laplacian(image, laplacian, CV_32F);
  return cv::mean(cv::abs(laplacian))[0];
}

TEST(SimulateScenarios, PaperRapidShakesBetweenFrames40And60AndBlurs) {
  const Scenario s = LoadScenario(PathOf("paper_rapid"));
  const MotionModel motion(s.motion);
  double peak_inside = 0.0, peak_outside = 0.0;
  for (double t = 0.0; t <= s.duration_s; t += 0.001) {
    const double rate = motion.StateAt(t).w_W_radps.norm();
    const bool inside = t >= FrameTime_s(s, 40) && t <= FrameTime_s(s, 60);
    (inside ? peak_inside : peak_outside) = std::max(inside ? peak_inside : peak_outside, rate);
  }
  EXPECT_GE(peak_inside, 4.0);
  EXPECT_LT(peak_outside, 1e-9);
  std::cout << "paper_rapid: peak angular rate " << peak_inside << " rad/s\n";

  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Scene scene(s.scene, s.seed);
  RenderOptions options = s.render;
  options.noise_sigma_grey = 0.0;  // the sharpness measure would see the pixel noise
  const Renderer renderer(scene, *camera, options);
  const PoseFunction pose_at = [&motion](double t) { return motion.PoseAt(t); };
  FrameRenderInfo still, shaken;
  const cv::Mat sharp = renderer.RenderFrame(pose_at, FrameTime_s(s, 30), 1, &still);
  const cv::Mat blurred = renderer.RenderFrame(pose_at, FrameTime_s(s, 50), 1, &shaken);
  EXPECT_EQ(still.subframes, 1);
  EXPECT_GE(shaken.subframes, 16);
  EXPECT_LT(Sharpness(blurred), 0.5 * Sharpness(sharp));
  std::cout << "paper_rapid frame 50: " << shaken.subframes << " sub-frames, image motion " << shaken.image_motion_px
            << " px, sharpness " << Sharpness(blurred) << " (frame 30: " << Sharpness(sharp) << ")\n";
}

TEST(SimulateScenarios, PaperRobotMovesAsFigures9And10) {
  const Scenario s = LoadScenario(PathOf("paper_robot"));
  const MotionModel motion(s.motion);
  auto at = [&](double t) { return motion.StateAt(t).p_WI_m; };
  // Motion 1 (0-9 s): backward.
  const Eigen::Vector3d d1 = at(9.0) - at(0.0);
  EXPECT_LT(d1.z(), -1.5);
  EXPECT_LT(std::abs(d1.x()), 0.1);
  // Motion 2 (13-20 s): diagonally forward right (right is -x).
  const Eigen::Vector3d d2 = at(20.0) - at(13.0);
  EXPECT_GT(d2.z(), 0.5);
  EXPECT_LT(d2.x(), -0.5);
  EXPECT_NEAR(std::abs(d2.x()), d2.z(), 0.2);
  // Motion 3 (23-31 s): diagonally forward left.
  const Eigen::Vector3d d3 = at(31.0) - at(23.0);
  EXPECT_GT(d3.z(), 0.5);
  EXPECT_GT(d3.x(), 0.5);
  // Ending near the start.
  EXPECT_LT(Eigen::Vector2d(at(s.duration_s).x(), at(s.duration_s).z()).norm(), 0.15);
  // The body path stands still between the motions (the interface only turns with the torso).
  for (const auto& [from, to] : {std::pair{9.0, 13.0}, {20.0, 23.0}}) {
    EXPECT_LT((at(to) - at(from)).norm(), 1e-9);
  }
}

TEST(SimulateScenarios, MapGrowthBringsAtLeast120DistinctCornersIntoView) {
  const Scenario s = LoadScenario(PathOf("map_growth"));
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Scene scene(s.scene, s.seed);
  const MotionModel motion(s.motion);
  RenderOptions options = s.render;
  options.exposure_s = 0.0;  // the corners are what matters here, not the blur
  const Renderer renderer(scene, *camera, options);
  const PoseFunction pose_at = [&motion](double t) { return motion.PoseAt(t); };
  // Shi-Tomasi corners of frames one second apart, located in 3D by ray casting and counted
  // once per 5 cm cell.
  constexpr double kCell_m = 0.05;
  std::set<std::tuple<long, long, long>> cells;
  for (double t = 0.0; t <= s.duration_s; t += 1.0) {
    const Pose pose = motion.PoseAt(t);
    const cv::Mat image = renderer.RenderFrame(pose_at, t, StreamSeed(s.seed, RandomStream::kImageNoise, 0));
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(image, corners, 50, 0.05, 10.0);
    for (const cv::Point2f& c : corners) {
      const std::optional<RayHit> hit =
          scene.CastRay(pose.p_WI_m, pose.R_WI * camera->Unproject(Eigen::Vector2d(c.x, c.y)));
      ASSERT_TRUE(hit.has_value());
      cells.insert({std::lround(hit->p_W_m.x() / kCell_m), std::lround(hit->p_W_m.y() / kCell_m),
                    std::lround(hit->p_W_m.z() / kCell_m)});
    }
  }
  EXPECT_GE(cells.size(), 120u);
  std::cout << "map_growth: " << cells.size() << " distinct corners\n";
}

}  // namespace
}  // namespace mimic::tools::simulate
