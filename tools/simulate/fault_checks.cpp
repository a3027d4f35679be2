#include "tools/simulate/fault_checks.h"

#include <Eigen/Geometry>
#include <string>

#include "tools/simulate/occluder_path.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;

constexpr double kHalf = 0.5;

std::string Seconds(double t_s) { return std::to_string(t_s) + " s"; }

// A fault that ends at end_s must end within the run.
void CheckEnd(const ConfigNode& node, const std::string& key, const std::string& what, double end_s,
              double duration_s) {
  if (end_s > duration_s) {
    node.Fail(key, what + " ends at " + Seconds(end_s) + ", after the run (duration_s = " + Seconds(duration_s) + ")");
  }
}

void CheckGaps(const ConfigNode& dropouts, const char* key, const std::vector<TimeGapOptions>& gaps,
               double duration_s) {
  if (gaps.empty()) return;
  const std::vector<ConfigNode> nodes = dropouts.Sequence(key);
  for (size_t i = 0; i < gaps.size(); ++i) {
    CheckEnd(nodes[i], "duration_s", "the gap from " + Seconds(gaps[i].start_s), gaps[i].end_s(), duration_s);
  }
}

// The axis-aligned bounds of a set of points.
Eigen::AlignedBox3d Bounds(const std::array<Eigen::Vector3d, kBoxCorners>& corners) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& c : corners) box.extend(c);
  return box;
}

// A scene box's axis-aligned bounds (conservative for a turned box).
Eigen::AlignedBox3d Bounds(const BoxOptions& b) {
  const Eigen::Matrix3d R_WL = Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return Bounds(BoxCorners_W(kHalf * (b.min_W_m + b.max_W_m), R_WL, kHalf * (b.max_W_m - b.min_W_m)));
}

// Open boxes overlap (touching faces do not).
bool Overlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  return (a.min().array() < b.max().array()).all() && (b.min().array() < a.max().array()).all();
}

void CheckOccluder(const ConfigNode& node, const Scenario& s, const MotionModel& motion, double check_rate_hz,
                   double clearance_m) {
  const OccluderOptions& o = s.faults.occluder;
  const std::vector<ConfigNode> waypoints = node.Sequence("waypoints");
  CheckEnd(waypoints.back(), "t_s", "the occluder's walk", o.last_s(), s.duration_s);
  const RoomOptions& room = s.scene.room;
  if (o.size_m.y() > room.max_W_m.y() - room.min_W_m.y() - clearance_m) {
    node.Fail("size_m", "the occluder is " + std::to_string(o.size_m.y()) + " m tall: it does not fit under the ceiling");
  }
  const OccluderPath path(o, room.min_W_m.y());
  const Eigen::Vector3d lo = room.min_W_m.array() + clearance_m;
  const Eigen::Vector3d hi = room.max_W_m.array() - clearance_m;
  // Its own times (the waypoints'), the room check's rate between them.
  const core::Timestamp_ns first_ns = core::SecondsToNanoseconds(o.first_s());
  for (const core::Timestamp_ns offset_ns : SampleTimes_ns(check_rate_hz, o.last_s() - o.first_s())) {
    const double t_s = core::NanosecondsToSeconds(first_ns + offset_ns);
    const Eigen::AlignedBox3d bounds = Bounds(path.Corners_W(t_s));
    const std::string when = " at t = " + Seconds(t_s);
    // The floor is its footing: only the walls and the ceiling need the clearance.
    if (bounds.min().x() < lo.x() || bounds.min().z() < lo.z() || (bounds.max().array() > hi.array()).any()) {
      node.Fail("waypoints", "the occluder leaves the room (or comes within " + std::to_string(clearance_m) +
                                 " m of a wall)" + when);
    }
    for (const BoxOptions& box : s.scene.boxes) {
      if (Overlap(bounds, Bounds(box))) {
        node.Fail("waypoints", "the occluder walks into box '" + box.name + "'" + when +
                                   " (their axis-aligned bounds overlap)");
      }
    }
    if (path.Contains(motion.StateAt(t_s).p_WI_m, clearance_m, t_s)) {
      node.Fail("waypoints", "the occluder comes within " + std::to_string(clearance_m) + " m of the interface" + when);
    }
  }
}

void CheckMarkerFramesKept(const ConfigNode& dropouts, const Scenario& s) {
  for (const MarkerEventOptions& e : s.markers.events) {
    const core::Timestamp_ns t_ns = SampleTime_ns(e.frame, s.camera.rate_hz);
    if (InAnyGap(s.faults.dropouts.camera_gaps, t_ns)) {
      dropouts.Fail("camera_gaps", "a gap drops frame " + std::to_string(e.frame) + ", a marker event's");
    }
  }
}

}  // namespace

void CheckFaultsInRun(const ConfigNode& root, const Scenario& s, const MotionModel& motion, double check_rate_hz,
                      double clearance_m) {
  if (!root.Has("faults")) return;
  const ConfigNode faults = root.Section("faults");
  const ImageFaultOptions& image = s.faults.image;
  // A section at its defaults changes nothing and is not checked.
  if (image.light_change.enabled()) {
    CheckEnd(faults, "light_change", "the light change (start_s + 2 ramp_s + hold_s)", image.light_change.end_s(),
             s.duration_s);
  }
  if (image.exposure_step.enabled() && image.exposure_step.t_s > s.duration_s) {
    faults.Section("exposure_step")
        .Fail("t_s", "the step at " + Seconds(image.exposure_step.t_s) + " is after the run (duration_s = " +
                         Seconds(s.duration_s) + ")");
  }
  if (image.lens_cover.enabled()) {
    CheckEnd(faults.Section("lens_cover"), "duration_s", "the cover (start_s + duration_s)", image.lens_cover.end_s(),
             s.duration_s);
  }
  if (faults.Has("dropouts")) {
    const ConfigNode dropouts = faults.Section("dropouts");
    CheckGaps(dropouts, "camera_gaps", s.faults.dropouts.camera_gaps, s.duration_s);
    CheckGaps(dropouts, "imu_gaps", s.faults.dropouts.imu_gaps, s.duration_s);
    CheckGaps(dropouts, "orientation_gaps", s.faults.dropouts.orientation_gaps, s.duration_s);
    CheckMarkerFramesKept(dropouts, s);
  }
  if (s.faults.occluder.enabled()) {
    CheckOccluder(faults.Section("occluder"), s, motion, check_rate_hz, clearance_m);
  }
}

}  // namespace mimic::tools::simulate
