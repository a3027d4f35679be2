#include "tools/teleop/teleop_options.h"

namespace mimic::tools {

TeleopLoopOptions LoadTeleopLoopOptions(const core::ConfigNode& node) {
  using core::Range;
  TeleopLoopOptions o;
  o.lost_after_unmatched_frames =
      node.GetInt("lost_after_unmatched_frames", o.lost_after_unmatched_frames, Range::AtLeast(0));
  o.end_drain_max_s = node.GetDouble("end_drain_max_s", o.end_drain_max_s, Range::AtLeast(0.0));
  o.end_drain_poll_s = node.GetDouble("end_drain_poll_s", o.end_drain_poll_s, Range::Positive());
  return o;
}

}  // namespace mimic::tools
