#include "tools/simulate/scenario.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "core/camera.h"
#include "core/error.h"
#include "tools/simulate/fault_checks.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/random_scenario.h"
#include "tools/simulate/sample_times.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

constexpr double kDefaultCameraRate_hz = 30.0;
constexpr double kMaxCameraRate_hz = 1000.0;
constexpr double kMaxDuration_s = 3600.0;
constexpr double kMinGravity_mps2 = 0.0;
constexpr double kMaxGravity_mps2 = 20.0;
// The interface is checked to stay inside the room at this rate (well above any motion's
// bandwidth).
constexpr double kRoomCheckRate_hz = 100.0;
// ... and at least this far from the walls, so no pixel ray starts on a surface.
constexpr double kMinWallClearance_m = 0.05;

core::CameraCalibration LoadCamera(const ConfigNode& root) {
  const ConfigNode node = root.Section("camera");
  if (node.Has("T_BS")) {
    node.Fail("T_BS", "the camera frame is the interface frame I (the dataset's body): leave T_BS out");
  }
  core::CameraCalibration camera = core::LoadCameraCalibration(node);
  if (!node.Has("rate_hz")) camera.rate_hz = kDefaultCameraRate_hz;
  if (!(camera.rate_hz > 0.0) || camera.rate_hz > kMaxCameraRate_hz) {
    node.Fail("rate_hz", "must be in (0, " + std::to_string(kMaxCameraRate_hz) + "]");
  }
  try {
    core::MakeCamera(camera);
  } catch (const core::Error& e) {
    root.Fail("camera", e.what());
  }
  return camera;
}

std::string Format(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

// True when p_W lies inside the box grown by `margin` on every side.
bool InsideBox(const BoxOptions& box, const Eigen::Vector3d& p_W, double margin) {
  const Eigen::Vector3d center = 0.5 * (box.min_W_m + box.max_W_m);
  const Eigen::Vector3d half = 0.5 * (box.max_W_m - box.min_W_m);
  const Eigen::Vector3d p_L =
      Eigen::AngleAxisd(-box.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() * (p_W - center);
  return (p_L.cwiseAbs().array() < (half.array() + margin)).all();
}

// The interface must stay inside the room and outside the boxes, clear of their surfaces, for
// the whole duration (the camera would otherwise see the inside of a wall).
void CheckInsideRoom(const ConfigNode& root, const Scenario& s, const MotionModel& motion) {
  const Eigen::Vector3d lo = s.scene.room.min_W_m.array() + kMinWallClearance_m;
  const Eigen::Vector3d hi = s.scene.room.max_W_m.array() - kMinWallClearance_m;
  for (const core::Timestamp_ns t_ns : SampleTimes_ns(kRoomCheckRate_hz, s.duration_s)) {
    const double t_s = core::NanosecondsToSeconds(t_ns);
    const Eigen::Vector3d p = motion.StateAt(t_s).p_WI_m;
    const std::string when = " at t = " + std::to_string(t_s) + " s, at " + Format(p);
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) {
      root.Section("motion").Fail("waypoints", "the interface leaves the room (or comes within " +
                                                   std::to_string(kMinWallClearance_m) + " m of a wall)" + when);
    }
    for (const BoxOptions& box : s.scene.boxes) {
      if (InsideBox(box, p, kMinWallClearance_m)) {
        root.Section("motion").Fail("waypoints", "the interface enters box '" + box.name + "'" + when);
      }
    }
  }
}

// Each marker event must fall inside the duration, with the interface over its marker.
void CheckMarkerEvents(const ConfigNode& root, const Scenario& s, const MotionModel& motion) {
  if (s.markers.events.empty()) return;
  const std::vector<ConfigNode> events = root.Section("markers").Sequence("events");
  const core::Timestamp_ns end_ns = core::SecondsToNanoseconds(s.duration_s);
  for (size_t i = 0; i < s.markers.events.size(); ++i) {
    const MarkerEventOptions& e = s.markers.events[i];
    const core::Timestamp_ns t_ns = SampleTime_ns(e.frame, s.camera.rate_hz);
    if (t_ns > end_ns) events[i].Fail("frame", "frame " + std::to_string(e.frame) + " is after duration_s");
    const Eigen::Vector3d p = motion.StateAt(core::NanosecondsToSeconds(t_ns)).p_WI_m;
    const core::FloorMarker* marker = s.markers.map.FindMarker(e.marker_id);
    const double offset = std::hypot(p.x() - marker->x_W_m, p.z() - marker->z_W_m);
    if (offset > s.markers.max_offset_m) {
      events[i].Fail("frame", "at frame " + std::to_string(e.frame) + " the interface is at (x, z) = (" +
                                  std::to_string(p.x()) + ", " + std::to_string(p.z()) + "), " +
                                  std::to_string(offset) + " m from marker " + std::to_string(e.marker_id) +
                                  " (markers.max_offset_m = " + std::to_string(s.markers.max_offset_m) + ")");
    }
  }
}

}  // namespace

Scenario LoadScenario(const std::string& path, std::int64_t draw_seed) {
  const core::ConfigFile file = core::ConfigFile::Open(path);
  const ConfigNode root = file.Root();
  Scenario s;
  s.file = path;
  s.seed = static_cast<std::uint64_t>(root.GetInt("seed", static_cast<int>(s.seed), Range::AtLeast(0)));
  if (root.Has("random")) {
    RandomOptions options = LoadRandomOptions(root.Section("random"));
    if (root.Has("camera")) options.camera = LoadCamera(root);
    for (const char* drawn : {"duration_s", "gravity_mps2", "render", "scene", "motion", "inertial_unit",
                              "ground_truth", "markers", "faults"}) {
      if (root.Has(drawn)) {
        root.Fail(drawn, "is drawn from the random: section (a file with one holds only seed, random and camera)");
      }
    }
    file.CheckAllKeysUsed();
    s = DrawScenario(options, draw_seed >= 0 ? static_cast<std::uint64_t>(draw_seed) : s.seed, path);
    s.drawn = true;
    return s;
  }
  s.duration_s = root.RequireDouble("duration_s", Range::Between(0.0, kMaxDuration_s));
  s.gravity_mps2 = root.GetDouble("gravity_mps2", s.gravity_mps2, Range::Between(kMinGravity_mps2, kMaxGravity_mps2));
  s.camera = LoadCamera(root);
  if (root.Has("render")) s.render = LoadRenderOptions(root.Section("render"));
  s.scene = LoadSceneOptions(root.Section("scene"));
  s.motion = LoadMotionOptions(root.Section("motion"));
  if (root.Has("inertial_unit")) s.inertial_unit = LoadInertialUnitOptions(root.Section("inertial_unit"));
  if (root.Has("ground_truth")) s.ground_truth = LoadGroundTruthOptions(root.Section("ground_truth"));
  if (root.Has("markers")) s.markers = LoadMarkerOptions(root.Section("markers"));
  if (root.Has("faults")) s.faults = LoadFaultOptions(root.Section("faults"));
  file.CheckAllKeysUsed();

  const MotionModel motion(s.motion);
  CheckInsideRoom(root, s, motion);
  CheckMarkerEvents(root, s, motion);
  CheckFaultsInRun(root, s, motion, kRoomCheckRate_hz, kMinWallClearance_m);
  return s;
}

}  // namespace mimic::tools::simulate
