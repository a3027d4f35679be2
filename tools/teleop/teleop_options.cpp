#include "tools/teleop/teleop_options.h"

namespace mimic::tools {

TeleopLoopOptions LoadTeleopLoopOptions(const core::ConfigNode& node) {
  using core::Range;
  TeleopLoopOptions o;
  o.lost_after_unmatched_frames =
      node.GetInt("lost_after_unmatched_frames", o.lost_after_unmatched_frames, Range::AtLeast(0));
  o.end_drain_max_s = node.GetDouble("end_drain_max_s", o.end_drain_max_s, Range::AtLeast(0.0));
  o.end_drain_poll_s = node.GetDouble("end_drain_poll_s", o.end_drain_poll_s, Range::Positive());
  o.prediction.enabled = node.GetBool("predict_command_pose", o.prediction.enabled);
  o.prediction.actuation_delay_s =
      node.GetDouble("actuation_delay_s", o.prediction.actuation_delay_s, Range::AtLeast(0.0));
  o.record.queue_capacity =
      node.GetInt("record_queue_capacity", o.record.queue_capacity, Range::AtLeast(1));
  o.record.writer_nice_increment =
      node.GetInt("record_writer_nice_increment", o.record.writer_nice_increment, Range::Between(0, 19));
  return o;
}

}  // namespace mimic::tools
