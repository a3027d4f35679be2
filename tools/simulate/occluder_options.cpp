#include "tools/simulate/occluder_options.h"

#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

// A box person: from a thin board to a small wardrobe, not larger than the room's walls are
// tall (the room check refuses what does not fit).
constexpr double kMinSize_m = 0.05;
constexpr double kMaxSize_m = 3.0;
// As motion.waypoints' yaw: may wind past +-180 deg.
constexpr double kMaxYaw_deg = 720.0;

OccluderWaypointOptions LoadWaypoint(const ConfigNode& node) {
  OccluderWaypointOptions w;
  w.t_s = node.RequireDouble("t_s", Range::AtLeast(0.0));
  w.x_m = node.RequireDouble("x_m");
  w.z_m = node.RequireDouble("z_m");
  w.yaw_rad = GetDegreesAsRadians(node, "yaw_deg", 0.0, Range::Between(-kMaxYaw_deg, kMaxYaw_deg));
  w.stop = node.GetBool("stop", w.stop);
  return w;
}

}  // namespace

OccluderOptions LoadOccluderOptions(const ConfigNode& node) {
  OccluderOptions o;
  o.size_m = GetVector3(node, "size_m", o.size_m, Range::Between(kMinSize_m, kMaxSize_m));
  o.waypoints = LoadTimedWaypoints<OccluderWaypointOptions>(node, "waypoints", LoadWaypoint);
  return o;
}

}  // namespace mimic::tools::simulate
