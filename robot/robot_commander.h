#pragma once
// The robot layer as the estimator sees it: one call per camera frame. It runs the command
// policy, records every decision (commands.csv) and hands the commands it sent to the link.
// Nothing here waits for the network: the link queues and returns.

#include <vector>

#include "robot/command_log.h"
#include "robot/command_policy.h"
#include "robot/robot_link.h"

namespace mimic::robot {

class RobotCommander {
 public:
  // `link` must outlive the commander; `log` may be null (no commands.csv).
  RobotCommander(const PolicyOptions& options, RobotLink* link, CommandLogWriter* log);

  // `frame_arrival_ns` (steady clock, robot/clock.h): when the camera frame behind `pose`
  // arrived, so the link can report frame-to-command latency; 0 when unknown.
  void OnPose(const PoseInput& pose, core::Timestamp_ns frame_arrival_ns);

  // Records the policy's shutdown stop and shuts the link down (which sends the stop and waits
  // a bounded time for its ack). True when the robot acknowledged the stop. Afterwards
  // last_decisions() holds that stop alone.
  bool Shutdown(core::Timestamp_ns t_ns);

  // The decisions of the last OnPose (or the stop of Shutdown), for a caller that keeps the
  // record itself (e.g. in a run folder) rather than through `log`.
  const std::vector<CommandDecision>& last_decisions() const { return decisions_; }
  std::int64_t link_rejections() const { return link_rejections_; }

 private:
  CommandPolicy policy_;
  RobotLink* link_;
  CommandLogWriter* log_;
  std::vector<CommandDecision> decisions_;  // reused: no allocation per frame
  std::int64_t link_rejections_ = 0;
};

}  // namespace mimic::robot
