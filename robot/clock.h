#pragma once
// The monotonic clock the robot layer measures latencies and timeouts with. On Linux,
// std::chrono::steady_clock is CLOCK_MONOTONIC, so two processes on one machine (the
// teleoperation client and mimic_robot_sim) read the same clock.
//
// TcpRobotLink and the simulated robot's server read time through a Clock, so that their
// timeouts (heartbeat, estimator silence) and periods (state messages, heartbeats) can be tested
// on a clock the test advances (tests/robot/manual_clock.h) instead of against wall-clock windows.

#include <chrono>

#include "core/time.h"

namespace mimic::robot {

inline core::Timestamp_ns SteadyNow_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic: never smaller than an earlier reading. Callable from any thread.
  virtual core::Timestamp_ns Now_ns() const = 0;
};

class SteadyClock final : public Clock {
 public:
  core::Timestamp_ns Now_ns() const override { return SteadyNow_ns(); }
};

}  // namespace mimic::robot
