#pragma once
// A RobotLink that records what it is given: for tests, and for runs without a robot. It
// validates exactly as TcpRobotLink does, so a command it accepts would have left.

#include <vector>

#include "robot/robot_link.h"

namespace mimic::robot {

class RecordingRobotLink final : public RobotLink {
 public:
  explicit RecordingRobotLink(const CommandLimits& limits) : limits_(limits) {}

  SendResult Send(const RobotCommand& command, core::Timestamp_ns origin_ns) override;
  void KeepAlive() override { ++keep_alives_; }
  std::optional<RobotState> LatestState() const override { return state_; }
  bool connected() const override { return connected_; }
  LinkStats Stats() const override { return stats_; }
  bool Shutdown() override;

  const std::vector<RobotCommand>& commands() const { return commands_; }
  std::int64_t keep_alives() const { return keep_alives_; }
  bool shut_down() const { return shut_down_; }
  void set_connected(bool connected) { connected_ = connected; }
  void set_state(const RobotState& state) { state_ = state; }

 private:
  CommandLimits limits_;
  std::vector<RobotCommand> commands_;
  std::optional<RobotState> state_;
  LinkStats stats_;
  std::int64_t keep_alives_ = 0;
  bool connected_ = true;
  bool shut_down_ = false;
};

}  // namespace mimic::robot
