#pragma once
// The estimator's side of the connection to a robot: hand over a command and return at once.
// TcpRobotLink talks the robot protocol (docs/robot-protocol.md) from its own thread;
// RecordingRobotLink keeps what it is given (tests, replays without a robot).

#include <cstdint>
#include <optional>
#include <string>

#include "core/time.h"
#include "robot/latency_recorder.h"
#include "robot/protocol.h"
#include "robot/robot_command.h"

namespace mimic::robot {

struct SendResult {
  bool queued = false;
  std::string reason;  // why not, when !queued (a ValidateCommand reason, or "shut_down")
};

// The robot's last reported state and when it arrived (steady clock, robot/clock.h).
struct RobotState {
  RobotStateMessage reported;
  core::Timestamp_ns received_ns = 0;
};

struct LinkStats {
  bool connected = false;
  std::int64_t connections = 0;       // connections that completed the hello
  std::int64_t connect_failures = 0;  // attempts that failed, and connections that broke
  std::int64_t commands_queued = 0;
  std::int64_t commands_replaced = 0;  // superseded in the queue by a newer one of their kind
  std::int64_t commands_rejected = 0;  // refused by Send (invalid values, or after Shutdown)
  std::int64_t commands_resent = 0;    // the latest move / head, sent again after a reconnect
  std::int64_t commands_written = 0;   // whole command lines handed to the socket
  std::int64_t heartbeats_written = 0;
  std::int64_t acks = 0;
  std::int64_t nacks = 0;
  std::string last_nack_reason;
  std::int64_t states = 0;           // state messages received
  std::int64_t malformed = 0;        // lines from the robot that did not decode
  std::int64_t estimator_stops = 0;  // stops sent because the estimator went silent
  LatencySummary send_latency;       // Send() until the command's last byte went to the socket
  LatencySummary origin_latency;     // its origin (the camera frame's arrival) until then
  LatencySummary ack_rtt;            // a command or heartbeat written until its answer arrived
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;

  // Validates `command` and queues it; never waits for the network. A queued command replaces
  // an unsent one of the same kind (only the latest target matters), and a stop replaces every
  // unsent command. `origin_ns` (steady clock): when the data that caused the command arrived,
  // e.g. the camera frame, for the latency figures; 0 when unknown.
  virtual SendResult Send(const RobotCommand& command, core::Timestamp_ns origin_ns) = 0;
  // The estimator is alive; call once per frame (Send counts too). See estimator_timeout_s.
  virtual void KeepAlive() = 0;
  virtual std::optional<RobotState> LatestState() const = 0;
  virtual bool connected() const = 0;
  virtual LinkStats Stats() const = 0;
  // Sends a stop and waits, at most shutdown_timeout_s, for the robot to acknowledge it; then
  // closes the link. Later Sends are refused. True when the robot acknowledged the stop. Call it
  // from the thread that calls Send, not from a signal handler.
  virtual bool Shutdown() = 0;
};

}  // namespace mimic::robot
