#include "robot/recording_robot_link.h"

namespace mimic::robot {

namespace {
constexpr char kShutDown[] = "shut_down";
}  // namespace

SendResult RecordingRobotLink::Send(const RobotCommand& command, core::Timestamp_ns /*origin_ns*/) {
  ++keep_alives_;
  SendResult result;
  result.reason = shut_down_ ? kShutDown : ValidateCommand(command, limits_);
  if (!result.reason.empty()) {
    ++stats_.commands_rejected;
    return result;
  }
  commands_.push_back(command);
  ++stats_.commands_queued;
  ++stats_.commands_written;
  result.queued = true;
  return result;
}

bool RecordingRobotLink::Shutdown() {
  if (shut_down_) return true;
  commands_.push_back(RobotCommand::Stop());
  shut_down_ = true;
  return true;
}

}  // namespace mimic::robot
