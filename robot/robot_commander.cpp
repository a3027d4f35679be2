#include "robot/robot_commander.h"

#include <glog/logging.h>

namespace mimic::robot {

RobotCommander::RobotCommander(const PolicyOptions& options, RobotLink* link, CommandLogWriter* log)
    : policy_(options), link_(link), log_(log) {
  CHECK(link_ != nullptr);
}

void RobotCommander::OnPose(const PoseInput& pose, core::Timestamp_ns frame_arrival_ns) {
  decisions_.clear();
  {
    // Held from reading the stop to the last Send, so that an operator's stop engaged meanwhile
    // comes after this frame's commands, never before one of them.
    std::lock_guard<std::mutex> lock(link_mutex_);
    PoseInput decided = pose;
    decided.operator_stop = operator_stop_;
    policy_.Decide(decided, &decisions_);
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
  }
  if (log_ != nullptr) log_->Append(decisions_);
}

bool RobotCommander::Shutdown(core::Timestamp_ns t_ns) {
  const CommandDecision stop = policy_.Shutdown(t_ns);
  decisions_.assign(1, stop);
  if (log_ != nullptr) log_->Append(stop);
  {
    std::lock_guard<std::mutex> lock(link_mutex_);
    shut_down_ = true;  // from here on the operator's thread leaves the link alone
  }
  // The link's Shutdown sends the stop itself, after dropping anything still queued. Outside
  // the lock: it waits (boundedly) for the robot's ack, and the operator's page must not.
  return link_->Shutdown();
}

bool RobotCommander::EngageOperatorStop() {
  std::lock_guard<std::mutex> lock(link_mutex_);
  if (operator_stop_ || shut_down_) return false;
  operator_stop_ = true;
  const SendResult result = link_->Send(RobotCommand::Stop(), /*origin_ns=*/0);
  if (result.queued) {
    ++operator_stops_sent_;
  } else {
    // A stop is always valid; only a link shut down refuses it, and then the robot is stopped.
    LOG(ERROR) << "robot: the link refused the operator's stop: " << result.reason;
  }
  LOG(WARNING) << "robot: operator's emergency stop engaged; commands withheld until resume";
  return true;
}

bool RobotCommander::ReleaseOperatorStop() {
  std::lock_guard<std::mutex> lock(link_mutex_);
  if (!operator_stop_) return false;
  operator_stop_ = false;
  LOG(WARNING) << "robot: operator's emergency stop released";
  return true;
}

bool RobotCommander::operator_stopped() const {
  std::lock_guard<std::mutex> lock(link_mutex_);
  return operator_stop_;
}

std::int64_t RobotCommander::operator_stops_sent() const {
  std::lock_guard<std::mutex> lock(link_mutex_);
  return operator_stops_sent_;
}

}  // namespace mimic::robot
