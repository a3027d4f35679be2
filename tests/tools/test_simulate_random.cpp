// Random scenes (issue 17, item 1): a drawn scenario is deterministic per seed, every drawn
// value lies in its range, the written scenario file reads back to the same scenario, and the
// walk starts at W's origin facing the screen with its four corners (the known features) in
// view and unoccluded, as the hand-made scenarios do.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "core/camera.h"
#include "tests/child_process.h"
#include "tests/error_of.h"
#include "tests/tools/simulate_test_files.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/random_scenario.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario_writer.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::simulate {
namespace {

constexpr int kSeeds = 50;
constexpr double kSampleRate_hz = 10.0;

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("mimic_test_random_" + name)).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Scenario WriteAndReadBack(const Scenario& s, const std::string& dir) {
  const std::string path = dir + "/scenario.yaml";
  WriteScenarioFile(s, "test", path);
  return LoadScenario(path);
}

cv::Mat RenderFrameOf(const Scenario& s, int frame) {
  const Scene scene(s.scene, s.seed);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
  const Renderer renderer(scene, *camera, s.render);
  const MotionModel motion(s.motion);
  const PoseFunction pose_at = [&](double t_s) { return motion.PoseAt(t_s); };
  const double t_s = core::NanosecondsToSeconds(SampleTime_ns(frame, s.camera.rate_hz));
  return renderer.RenderFrame(pose_at, t_s, StreamSeed(s.seed, RandomStream::kImageNoise, frame));
}

TEST(SimulateRandom, TheSameSeedDrawsTheSameScenarioAndFrames) {
  const RandomOptions options;
  const Scenario a = DrawScenario(options, 7, "test");
  const Scenario b = DrawScenario(options, 7, "test");
  EXPECT_EQ(ScenarioYaml(a, ""), ScenarioYaml(b, ""));
  EXPECT_NE(ScenarioYaml(a, ""), ScenarioYaml(DrawScenario(options, 8, "test"), ""));
  const int last_frame = static_cast<int>(a.duration_s * a.camera.rate_hz) - 1;
  for (const int frame : {0, last_frame / 2}) {
    const cv::Mat fa = RenderFrameOf(a, frame);
    const cv::Mat fb = RenderFrameOf(b, frame);
    ASSERT_EQ(fa.size(), fb.size());
    EXPECT_EQ(cv::countNonZero(fa != fb), 0) << "frame " << frame;
  }
}

void ExpectIn(const Interval& i, double x, const std::string& what) {
  EXPECT_TRUE(i.Contains(x)) << what << " = " << x << " outside [" << i.min << ", " << i.max << "]";
}

// The longest stretch of time during which the interface looks away from the screen (its
// optical axis more than 90 deg off the direction to the screen's centre).
double LongestTurnedAway_s(const Scenario& s, const MotionModel& motion) {
  double longest = 0.0, run = 0.0;
  const double dt = 1.0 / kSampleRate_hz;
  for (double t = 0.0; t <= s.duration_s; t += dt) {
    const InterfaceState st = motion.StateAt(t);
    const Eigen::Vector3d to_screen = s.scene.screen.center_W_m - st.p_WI_m;
    const Eigen::Vector3d axis = st.R_WI.col(2);
    const bool away = Eigen::Vector2d(axis.x(), axis.z()).dot(Eigen::Vector2d(to_screen.x(), to_screen.z())) < 0.0;
    run = away ? run + dt : 0.0;
    longest = std::max(longest, run);
  }
  return longest;
}

TEST(SimulateRandom, EveryDrawnValueLiesInItsRange) {
  const RandomOptions o;
  const TextureOptions paper;
  const MotionOptions mount;
  int away_scenes = 0, marker_events = 0, boxes = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scenario s = DrawScenario(o, static_cast<std::uint64_t>(seed), "test");
    const Eigen::Vector3d size = s.scene.room.max_W_m - s.scene.room.min_W_m;
    ExpectIn(o.room.width_m, size.x(), "room width");
    ExpectIn(o.room.length_m, size.z(), "room length");
    ExpectIn(o.room.height_m, size.y(), "room height");
    ExpectIn(o.room.start_height_m, -s.scene.room.min_W_m.y(), "start height");
    ExpectIn(o.room.left_fraction, s.scene.room.max_W_m.x() / size.x(), "left fraction");
    EXPECT_DOUBLE_EQ(s.scene.room.max_W_m.z(), s.scene.screen.center_W_m.z());
    ExpectIn(o.texture.rectangles_scale, s.scene.texture.rectangles_per_m2 / paper.rectangles_per_m2, "rectangles");
    ExpectIn(o.texture.discs_scale, s.scene.texture.discs_per_m2 / paper.discs_per_m2, "discs");
    ExpectIn(o.texture.checkers_scale, s.scene.texture.checkers_per_m2 / paper.checkers_per_m2, "checkers");
    ExpectIn(o.lighting.ambient, s.scene.lighting.ambient, "ambient");
    ExpectIn(o.lighting.diffuse, s.scene.lighting.diffuse, "diffuse");
    EXPECT_NEAR(s.scene.lighting.direction_W.norm(), 1.0, 1e-12);
    ExpectIn(o.lighting.elevation_rad, std::asin(std::min(1.0, s.scene.lighting.direction_W.y())), "elevation");
    ExpectIn(o.render.noise_sigma_grey, s.render.noise_sigma_grey, "noise");
    ExpectIn(o.render.exposure_s, s.render.exposure_s, "exposure");
    for (int axis = 0; axis < 3; ++axis) {
      ExpectIn(o.sensors.gyro_bias_radps, s.inertial_unit.imu.initial_gyro_bias_S_radps[axis], "gyro bias");
      ExpectIn(o.sensors.accel_bias_mps2, s.inertial_unit.imu.initial_accel_bias_S_mps2[axis], "accel bias");
    }
    ExpectIn(o.sensors.yaw_offset_O_rad, s.inertial_unit.orientation.yaw_offset_O_rad, "yaw offset");
    int furniture = 0, clutter = 0;
    for (const BoxOptions& b : s.scene.boxes) {
      const Eigen::Vector3d box = b.max_W_m - b.min_W_m;
      if (b.textured) {
        ++furniture;
        ExpectIn(o.boxes.furniture_height_m, box.y(), "furniture height");
        // Against a wall along x or along z: one side is the width, the other the depth.
        const bool along_x = o.boxes.furniture_width_m.Contains(box.x()) && o.boxes.furniture_depth_m.Contains(box.z());
        const bool along_z = o.boxes.furniture_width_m.Contains(box.z()) && o.boxes.furniture_depth_m.Contains(box.x());
        EXPECT_TRUE(along_x || along_z) << b.name << " " << box.transpose();
      } else {
        ++clutter;
        ExpectIn(o.boxes.clutter_height_m, box.y(), "clutter height");
        ExpectIn(o.boxes.clutter_size_m, box.x(), "clutter size");
        ExpectIn(o.boxes.clutter_size_m, box.z(), "clutter size");
        ExpectIn(o.boxes.clutter_yaw_rad, b.yaw_rad, "clutter yaw");
        ExpectIn(o.boxes.grey, b.grey, "clutter grey");
      }
      EXPECT_DOUBLE_EQ(b.min_W_m.y(), s.scene.room.min_W_m.y()) << b.name << " stands on the floor";
    }
    EXPECT_LE(furniture, o.boxes.furniture_count.max);
    EXPECT_LE(clutter, o.boxes.clutter_count.max);
    boxes += furniture + clutter;

    ExpectIn(o.walk.duration_s, s.duration_s, "duration");
    const MotionModel motion(s.motion);
    const Eigen::Vector2d start_body(-mount.p_BI_m.x(), -mount.p_BI_m.z());
    for (const WaypointOptions& w : s.motion.waypoints) {
      EXPECT_LE(Eigen::Vector2d(w.x_m - start_body.x(), w.z_m - start_body.y()).norm(), o.walk.max_distance_m + 1e-9);
      if (w.t_s > 0.0) ExpectIn(o.walk.pitch_rad, w.pitch_rad, "pitch");
    }
    // Between waypoints the body goes straight, so it stays within the distance too.
    const double away_s = LongestTurnedAway_s(s, motion);
    // The turn away and back adds at most half a turn each at the slowest rate.
    EXPECT_LE(away_s, o.walk.away_s.max + 2.0 * M_PI / o.walk.turn_rate_radps.min + 1.0 / kSampleRate_hz);
    if (away_s > o.walk.away_s.min) ++away_scenes;
    EXPECT_LE(static_cast<int>(s.markers.events.size()), o.walk.marker_count.max);
    for (const MarkerEventOptions& e : s.markers.events) {
      const double t = core::NanosecondsToSeconds(SampleTime_ns(e.frame, s.camera.rate_hz));
      const InterfaceState st = motion.StateAt(t);
      const core::FloorMarker* m = s.markers.map.FindMarker(e.marker_id);
      ASSERT_NE(m, nullptr);
      EXPECT_LT(std::hypot(st.p_WI_m.x() - m->x_W_m, st.p_WI_m.z() - m->z_W_m), 1e-9) << "marker " << e.marker_id;
      EXPECT_LT(st.v_W_mps.norm(), 1e-9) << "the user stands still on marker " << e.marker_id;
      ++marker_events;
    }
  }
  // The set exercises what the ranges allow.
  EXPECT_GT(away_scenes, kSeeds / 5);
  EXPECT_GT(marker_events, kSeeds / 2);
  EXPECT_GT(boxes, kSeeds * 2);
}

void ExpectSameScenario(const Scenario& a, const Scenario& b) {
  constexpr double kDegreeRounding = 1e-12;
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.camera.width_px, b.camera.width_px);
  EXPECT_EQ(a.camera.fu_px, b.camera.fu_px);
  EXPECT_EQ(a.camera.radtan, b.camera.radtan);
  EXPECT_EQ(a.render.noise_sigma_grey, b.render.noise_sigma_grey);
  EXPECT_EQ(a.render.exposure_s, b.render.exposure_s);
  EXPECT_EQ(a.scene.room.min_W_m, b.scene.room.min_W_m);
  EXPECT_EQ(a.scene.room.max_W_m, b.scene.room.max_W_m);
  EXPECT_EQ(a.scene.texture.rectangles_per_m2, b.scene.texture.rectangles_per_m2);
  EXPECT_EQ(a.scene.texture.discs_per_m2, b.scene.texture.discs_per_m2);
  EXPECT_EQ(a.scene.texture.checkers_per_m2, b.scene.texture.checkers_per_m2);
  EXPECT_EQ(a.scene.lighting.ambient, b.scene.lighting.ambient);
  EXPECT_EQ(a.scene.lighting.diffuse, b.scene.lighting.diffuse);
  EXPECT_TRUE(a.scene.lighting.direction_W.isApprox(b.scene.lighting.direction_W, kDegreeRounding));
  ASSERT_EQ(a.scene.boxes.size(), b.scene.boxes.size());
  for (size_t i = 0; i < a.scene.boxes.size(); ++i) {
    EXPECT_EQ(a.scene.boxes[i].name, b.scene.boxes[i].name);
    EXPECT_EQ(a.scene.boxes[i].min_W_m, b.scene.boxes[i].min_W_m);
    EXPECT_EQ(a.scene.boxes[i].max_W_m, b.scene.boxes[i].max_W_m);
    EXPECT_NEAR(a.scene.boxes[i].yaw_rad, b.scene.boxes[i].yaw_rad, kDegreeRounding);
    EXPECT_EQ(a.scene.boxes[i].textured, b.scene.boxes[i].textured);
    EXPECT_EQ(a.scene.boxes[i].grey, b.scene.boxes[i].grey);
  }
  EXPECT_EQ(a.inertial_unit.imu.initial_gyro_bias_S_radps, b.inertial_unit.imu.initial_gyro_bias_S_radps);
  EXPECT_EQ(a.inertial_unit.imu.initial_accel_bias_S_mps2, b.inertial_unit.imu.initial_accel_bias_S_mps2);
  EXPECT_NEAR(a.inertial_unit.orientation.yaw_offset_O_rad, b.inertial_unit.orientation.yaw_offset_O_rad,
              kDegreeRounding);
  ASSERT_EQ(a.motion.waypoints.size(), b.motion.waypoints.size());
  for (size_t i = 0; i < a.motion.waypoints.size(); ++i) {
    const WaypointOptions& wa = a.motion.waypoints[i];
    const WaypointOptions& wb = b.motion.waypoints[i];
    EXPECT_EQ(wa.t_s, wb.t_s);
    EXPECT_EQ(wa.x_m, wb.x_m);
    EXPECT_EQ(wa.z_m, wb.z_m);
    EXPECT_NEAR(wa.yaw_rad, wb.yaw_rad, kDegreeRounding);
    EXPECT_NEAR(wa.pitch_rad, wb.pitch_rad, kDegreeRounding);
    EXPECT_EQ(wa.stop, wb.stop);
  }
  ASSERT_EQ(a.markers.events.size(), b.markers.events.size());
  for (size_t i = 0; i < a.markers.events.size(); ++i) {
    EXPECT_EQ(a.markers.events[i].frame, b.markers.events[i].frame);
    EXPECT_EQ(a.markers.events[i].marker_id, b.markers.events[i].marker_id);
    EXPECT_EQ(a.markers.map.floor_markers[i].x_W_m, b.markers.map.floor_markers[i].x_W_m);
    EXPECT_EQ(a.markers.map.floor_markers[i].z_W_m, b.markers.map.floor_markers[i].z_W_m);
  }
}

TEST(SimulateRandom, TheWrittenScenarioReadsBackToTheSameAndPassesEveryCheck) {
  const std::string dir = TempDir("readback");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scenario drawn = DrawScenario(RandomOptions{}, static_cast<std::uint64_t>(seed), "test");
    // LoadScenario's checks: inside the room, outside the boxes, on the markers.
    const Scenario read = WriteAndReadBack(drawn, dir);
    EXPECT_FALSE(read.drawn);
    ExpectSameScenario(drawn, read);
  }
  std::filesystem::remove_all(dir);
}

TEST(SimulateRandom, AScenarioFileWithARandomSectionIsDrawnFromItsRanges) {
  const std::string dir = TempDir("section");
  const std::string path = dir + "/random.yaml";
  {
    std::ofstream f(path);
    f << "%YAML:1.0\nseed: 5\nrandom:\n  walk:\n    duration_s: [21.0, 22.0]\n  room:\n    width_m: [6.0, 6.5]\n";
  }
  const Scenario s = LoadScenario(path);
  EXPECT_TRUE(s.drawn);
  EXPECT_EQ(s.seed, 5u);
  EXPECT_GE(s.duration_s, 21.0);
  EXPECT_LE(s.duration_s, 22.0);
  const double width = s.scene.room.max_W_m.x() - s.scene.room.min_W_m.x();
  EXPECT_GE(width, 6.0);
  EXPECT_LE(width, 6.5);
  // The ranges the section leaves out are the built-in ones (in the struct's units).
  const RandomOptions defaults;
  for (const WaypointOptions& w : s.motion.waypoints) ExpectIn(defaults.walk.pitch_rad, w.pitch_rad, "pitch");
  ExpectIn(defaults.sensors.yaw_offset_O_rad, s.inertial_unit.orientation.yaw_offset_O_rad, "yaw offset");
  WriteAndReadBack(s, dir);  // passes LoadScenario's checks
  EXPECT_EQ(LoadScenario(path, 9).seed, 9u);  // --seed / --random replaces the file's
  {
    std::ofstream f(path);
    f << "%YAML:1.0\nrandom:\n  walk:\n    duration_s: [30.0, 20.0]\n";
  }
  const std::string error = test::ErrorOf([&] { LoadScenario(path); });
  EXPECT_NE(error.find("random.walk.duration_s"), std::string::npos) << error;
  EXPECT_NE(error.find(path), std::string::npos) << error;
  {
    std::ofstream f(path);
    f << "%YAML:1.0\nduration_s: 30.0\nrandom:\n  walk:\n    duration_s: [20.0, 30.0]\n";
  }
  const std::string beside = test::ErrorOf([&] { LoadScenario(path); });
  EXPECT_NE(beside.find("'duration_s'"), std::string::npos) << beside;
  EXPECT_NE(beside.find("drawn from the random: section"), std::string::npos) << beside;
  std::filesystem::remove_all(dir);
}

TEST(SimulateRandom, ConfigsRandomYamlWritesOutTheBuiltInRanges) {
  const Scenario from_file = LoadScenario("configs/scenarios/random.yaml", 3);
  EXPECT_TRUE(from_file.drawn);
  EXPECT_EQ(ScenarioYaml(from_file, ""), ScenarioYaml(DrawScenario(RandomOptions{}, 3, "test"), ""));
}

TEST(SimulateRandom, TheBuiltInCameraIsThePaperScenariosCamera) {
  const core::CameraCalibration paper = LoadScenario("configs/scenarios/paper_markers.yaml").camera;
  const core::CameraCalibration drawn = RandomOptions{}.camera;
  EXPECT_EQ(drawn.width_px, paper.width_px);
  EXPECT_EQ(drawn.height_px, paper.height_px);
  EXPECT_EQ(Eigen::Vector4d(drawn.fu_px, drawn.fv_px, drawn.cu_px, drawn.cv_px),
            Eigen::Vector4d(paper.fu_px, paper.fv_px, paper.cu_px, paper.cv_px));
  EXPECT_EQ(drawn.distortion, paper.distortion);
  EXPECT_EQ(drawn.radtan, paper.radtan);
  EXPECT_EQ(drawn.rate_hz, paper.rate_hz);
}

// Bad flags are exit status 2 with a message naming the flag, and nothing is written.
TEST(SimulateRandom, BadRandomFlagsAreBadInput) {
  const std::string dir = TempDir("flags");
  const std::string out = dir + "/out";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--random", "-2", "--out", out}, "--random"},
      {{"--random", "1", "--seed", "2", "--out", out}, "--seed"},
      {{"--random", "1", "--scenario", "configs/scenarios/paper_markers.yaml", "--out", out}, "random:"},
  };
  for (const auto& [args, expected] : cases) {
    const std::string log = dir + "/stderr.log";
    std::filesystem::remove(log);
    test::ChildProcess child(test::BinaryPath("mimic_simulate"), args, log);
    ASSERT_TRUE(child.started());
    EXPECT_EQ(child.Wait(60.0), 2) << args[1];
    const std::string message = test::ReadAll(log);
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  std::filesystem::remove_all(dir);
}

TEST(SimulateRandom, TheWalkStartsAtTheOriginFacingTheScreenWithItsCornersInView) {
  const RandomOptions o;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scenario s = DrawScenario(o, static_cast<std::uint64_t>(seed), "test");
    const MotionModel motion(s.motion);
    const Scene scene(s.scene, s.seed);
    const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(s.camera);
    // Standing still facing the screen for the bootstrap (I = W, as configs/*.yaml assume).
    for (const double t : {0.0, 0.5 * o.walk.bootstrap_hold_s.min, o.walk.bootstrap_hold_s.min}) {
      const InterfaceState st = motion.StateAt(t);
      EXPECT_LT(st.p_WI_m.norm(), 1e-12) << "t = " << t;
      EXPECT_TRUE(st.R_WI.isIdentity(1e-12)) << "t = " << t;
    }
    for (const Eigen::Vector3d& corner : scene.ScreenCorners_W()) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(camera->Project(corner, &uv));
      EXPECT_TRUE(camera->IsInImage(uv, 10.0)) << uv.transpose();
      // Nothing stands between the start and the corner (a ray a hair inside the corner).
      const Eigen::Vector3d inside = corner - 0.01 * corner.cwiseSign().cwiseProduct(Eigen::Vector3d(1, 1, 0));
      const std::optional<RayHit> hit = scene.CastRay(Eigen::Vector3d::Zero(), inside);
      ASSERT_TRUE(hit.has_value());
      EXPECT_EQ(hit->surface_id, scene.screen_surface_id());
      EXPECT_NEAR(hit->t, 1.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace mimic::tools::simulate
