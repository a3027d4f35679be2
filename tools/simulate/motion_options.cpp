#include "tools/simulate/motion_options.h"

#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;
using core::Range;

constexpr double kMaxYaw_deg = 720.0;   // yaw may wind past +-180 (a full turn and more)
constexpr double kMaxPitch_deg = 89.0;  // short of straight up/down, where yaw is undefined
constexpr double kMaxRoll_deg = 180.0;
constexpr double kMaxStepFrequency_hz = 5.0;
constexpr double kMaxGaitAmplitude_m = 0.2;
constexpr double kMaxGaitRoll_deg = 20.0;
constexpr double kMaxShoulderOffset_m = 1.0;

GaitOptions LoadGait(const ConfigNode& node) {
  GaitOptions g;
  g.step_frequency_hz = node.GetDouble("step_frequency_hz", g.step_frequency_hz,
                                       Range::Between(0.0, kMaxStepFrequency_hz));
  g.bob_amplitude_m = node.GetDouble("bob_amplitude_m", g.bob_amplitude_m,
                                     Range::Between(0.0, kMaxGaitAmplitude_m));
  g.sway_amplitude_m = node.GetDouble("sway_amplitude_m", g.sway_amplitude_m,
                                      Range::Between(0.0, kMaxGaitAmplitude_m));
  g.roll_amplitude_rad = GetDegreesAsRadians(node, "roll_amplitude_deg",
                                             g.roll_amplitude_rad / kRadiansPerDegree,
                                             Range::Between(0.0, kMaxGaitRoll_deg));
  g.half_amplitude_speed_mps = node.GetDouble("half_amplitude_speed_mps", g.half_amplitude_speed_mps,
                                              Range::Positive());
  return g;
}

WaypointOptions LoadWaypoint(const ConfigNode& node) {
  WaypointOptions w;
  w.t_s = node.RequireDouble("t_s", Range::AtLeast(0.0));
  w.x_m = node.RequireDouble("x_m");
  w.y_m = node.GetDouble("y_m", w.y_m);
  w.z_m = node.RequireDouble("z_m");
  w.yaw_rad = GetDegreesAsRadians(node, "yaw_deg", 0.0, Range::Between(-kMaxYaw_deg, kMaxYaw_deg));
  w.pitch_rad = GetDegreesAsRadians(node, "pitch_deg", 0.0, Range::Between(-kMaxPitch_deg, kMaxPitch_deg));
  w.roll_rad = GetDegreesAsRadians(node, "roll_deg", 0.0, Range::Between(-kMaxRoll_deg, kMaxRoll_deg));
  w.stop = node.GetBool("stop", w.stop);
  return w;
}

}  // namespace

MotionOptions LoadMotionOptions(const ConfigNode& node) {
  MotionOptions m;
  m.p_BI_m = GetVector3(node, "p_BI_m", m.p_BI_m,
                        Range::Between(-kMaxShoulderOffset_m, kMaxShoulderOffset_m));
  if (node.Has("gait")) m.gait = LoadGait(node.Section("gait"));
  m.waypoints = LoadTimedWaypoints<WaypointOptions>(node, "waypoints", LoadWaypoint);
  return m;
}

}  // namespace mimic::tools::simulate
