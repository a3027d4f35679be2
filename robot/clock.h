#pragma once
// The monotonic clock the robot layer measures latencies and timeouts with. On Linux,
// std::chrono::steady_clock is CLOCK_MONOTONIC, so two processes on one machine (the
// teleoperation client and mimic_robot_sim) read the same clock.

#include <chrono>

#include "core/time.h"

namespace mimic::robot {

inline core::Timestamp_ns SteadyNow_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace mimic::robot
