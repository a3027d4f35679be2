#include "robot/robot_commander.h"

#include <glog/logging.h>

namespace mimic::robot {

RobotCommander::RobotCommander(const PolicyOptions& options, RobotLink* link, CommandLogWriter* log)
    : policy_(options), link_(link), log_(log) {
  CHECK(link_ != nullptr);
}

void RobotCommander::OnPose(const PoseInput& pose, core::Timestamp_ns frame_arrival_ns) {
  decisions_.clear();
  policy_.Decide(pose, &decisions_);
  link_->KeepAlive();
  for (CommandDecision& d : decisions_) {
    if (!d.sent) continue;
    const SendResult result = link_->Send(d.command, frame_arrival_ns);
    if (!result.queued) {
      // The record must say what really left: this one did not.
      LOG(ERROR) << "robot: the link refused a " << CommandKindName(d.command.kind)
                 << " the policy sent: " << result.reason;
      d.sent = false;
      d.reason = DecisionReason::kLinkRejected;
      ++link_rejections_;
    }
  }
  if (log_ != nullptr) log_->Append(decisions_);
}

bool RobotCommander::Shutdown(core::Timestamp_ns t_ns) {
  const CommandDecision stop = policy_.Shutdown(t_ns);
  decisions_.assign(1, stop);
  if (log_ != nullptr) log_->Append(stop);
  // The link's Shutdown sends the stop itself, after dropping anything still queued.
  return link_->Shutdown();
}

}  // namespace mimic::robot
