#pragma once
// Options of the robot link (robot/tcp_robot_link.h): where the robot is, how often the client
// proves it is alive, and how it reconnects. Read from the config's `robot: link:` section
// (configs/paper.yaml documents each key); the address may be overridden by a tool's flag.

#include <string>

#include "core/config.h"

namespace mimic::robot {

// A TCP endpoint, written "tcp://HOST:PORT" (or "HOST:PORT"); HOST is an IPv4 address, a name,
// or an IPv6 address in brackets ("[::1]").
struct RobotAddress {
  std::string host;
  int port = 0;  // 0 is valid only for listening ("pick a free port")
};

// False with *error set when `text` is not such an address ("missing ':PORT'", ...).
bool ParseRobotAddress(const std::string& text, RobotAddress* address, std::string* error);
std::string FormatRobotAddress(const RobotAddress& address);  // "tcp://HOST:PORT"

struct LinkOptions {
  std::string address = "tcp://127.0.0.1:7420";
  // A connection attempt that has not completed in this time is abandoned.
  double connect_timeout_s = 0.5;
  // Reconnection waits double from min to max after each failed attempt, and return to min
  // once a connection has completed its hello.
  double reconnect_min_s = 0.1;
  double reconnect_max_s = 2.0;
  // A heartbeat this often; must be well below the robot's heartbeat timeout (0.5 s for
  // mimic_robot_sim), so a few lost ones do not stop the robot.
  double heartbeat_period_s = 0.1;
  // The robot sends state at 10 Hz or more; silence this long means it is gone (reconnect).
  double response_timeout_s = 1.0;
  // Shutdown() waits at most this long for its stop to be acknowledged.
  double shutdown_timeout_s = 0.3;
  // When the estimator has not called Send() or KeepAlive() for this long, the link stops the
  // robot itself: a stalled estimator must not leave the robot driving.
  double estimator_timeout_s = 0.5;
  // Bytes queued for a robot that does not read; beyond this the connection is dropped.
  int max_write_buffer_bytes = 65536;
};

// Fills and validates the options from the `link:` section; throws core::Error naming the file
// and key on a wrong type, an out-of-range value or inconsistent values.
LinkOptions LoadLinkOptions(const core::ConfigNode& node);

// "" when the options are consistent; otherwise what is wrong (used by the loader, and by
// tools that override a value from a flag).
std::string ValidateLinkOptions(const LinkOptions& options);

}  // namespace mimic::robot
