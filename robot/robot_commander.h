#pragma once
// The robot layer as the estimator sees it: one call per camera frame. It runs the command
// policy, records every decision (commands.csv) and hands the commands it sent to the link.
// Nothing here waits for the network: the link queues and returns.
//
// The operator's emergency stop (mimic_teleop --web) enters here, from another thread: it hands
// the link a stop at once, without waiting for the next frame, and latches; while it is engaged
// every pose is decided as a fault (reason operator_stop), so the policy's moves and heads are
// withheld until ReleaseOperatorStop, and the first move after it is a resume_after_stop.
// The link is not thread-safe (one writer), so its calls from either thread are serialized by
// one mutex; the operator's thread holds it only for one Send, which only queues.

#include <cstdint>
#include <mutex>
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

  // Any thread. Hands the link a stop now and withholds the policy's commands from the next
  // pose on, until ReleaseOperatorStop. False (nothing sent) when the stop was engaged already,
  // or after Shutdown (which stopped the robot for good).
  bool EngageOperatorStop();
  // Any thread. The next pose is decided normally again. False when the stop was not engaged.
  bool ReleaseOperatorStop();
  bool operator_stopped() const;
  // Stops handed to the link by EngageOperatorStop (the policy's own stop at the next pose is
  // counted among the decisions, not here).
  std::int64_t operator_stops_sent() const;

 private:
  CommandPolicy policy_;
  RobotLink* link_;
  CommandLogWriter* log_;
  std::vector<CommandDecision> decisions_;  // reused: no allocation per frame
  std::int64_t link_rejections_ = 0;

  // Serializes the link's calls between the estimator's thread and the operator's; guards the
  // three fields below.
  mutable std::mutex link_mutex_;
  bool operator_stop_ = false;
  bool shut_down_ = false;
  std::int64_t operator_stops_sent_ = 0;
};

}  // namespace mimic::robot
