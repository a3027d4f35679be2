#include "robot/policy_options.h"

namespace mimic::robot {

using core::Range;

namespace {
// A pan beyond half a turn either way, or a tilt beyond vertical, is not a head's range.
constexpr double kMaxPanMagnitude_rad = 3.14159265358979;
constexpr double kMaxTiltMagnitude_rad = 1.57079632679490;
}  // namespace

PolicyOptions LoadPolicyOptions(const core::ConfigNode& node) {
  PolicyOptions o;
  o.move_period_s = node.GetDouble("move_period_s", o.move_period_s, Range::Positive());
  o.head_period_s = node.GetDouble("head_period_s", o.head_period_s, Range::Positive());
  o.min_longitudinal_move_m =
      node.GetDouble("min_longitudinal_move_m", o.min_longitudinal_move_m, Range::AtLeast(0.0));
  o.min_lateral_move_m = node.GetDouble("min_lateral_move_m", o.min_lateral_move_m, Range::AtLeast(0.0));
  o.max_speed_mps = node.GetDouble("max_speed_mps", o.max_speed_mps, Range::Positive());
  // (0, 1]: 0 would be a stop, which is the inconsistent verdict's, and above 1 the robot would
  // go faster on a doubtful estimate than on a good one.
  o.doubtful_speed_scale =
      node.GetDouble("doubtful_speed_scale", o.doubtful_speed_scale, Range::Between(0.0, 1.0));
  if (o.doubtful_speed_scale <= 0.0) {
    node.Fail("doubtful_speed_scale",
              "must be above 0 (in (0, 1]); an inconsistent filter stops the robot");
  }
  const Range pan_range = Range::Between(-kMaxPanMagnitude_rad, kMaxPanMagnitude_rad);
  const Range tilt_range = Range::Between(-kMaxTiltMagnitude_rad, kMaxTiltMagnitude_rad);
  o.pan_min_rad = node.GetDouble("pan_min_rad", o.pan_min_rad, pan_range);
  o.pan_max_rad = node.GetDouble("pan_max_rad", o.pan_max_rad, pan_range);
  o.tilt_min_rad = node.GetDouble("tilt_min_rad", o.tilt_min_rad, tilt_range);
  o.tilt_max_rad = node.GetDouble("tilt_max_rad", o.tilt_max_rad, tilt_range);
  if (o.pan_min_rad >= o.pan_max_rad) node.Fail("pan_max_rad", "must exceed pan_min_rad");
  if (o.tilt_min_rad >= o.tilt_max_rad) node.Fail("tilt_max_rad", "must exceed tilt_min_rad");
  o.p_W_WE_m = node.GetVector("p_W_WE_m", o.p_W_WE_m);
  o.max_target_abs_m = node.GetDouble("max_target_abs_m", o.max_target_abs_m, Range::Positive());
  o.resume_after_fault_s =
      node.GetDouble("resume_after_fault_s", o.resume_after_fault_s, Range::AtLeast(0.0));
  if (node.Has("link")) o.link = LoadLinkOptions(node.Section("link"));
  return o;
}

CommandLimits PolicyCommandLimits(const PolicyOptions& options) {
  CommandLimits limits;
  limits.max_target_abs_m = options.max_target_abs_m;
  limits.max_speed_mps = options.max_speed_mps;
  limits.pan_min_rad = options.pan_min_rad;
  limits.pan_max_rad = options.pan_max_rad;
  limits.tilt_min_rad = options.tilt_min_rad;
  limits.tilt_max_rad = options.tilt_max_rad;
  return limits;
}

}  // namespace mimic::robot
