#pragma once
// The stop request every long-running tool takes from SIGINT and SIGTERM (mimic_teleop,
// mimic_robot_sim, mimic_ros_bridge): a lock-free atomic flag set by the handler (the one thing
// async-signal-safe to touch there), read by the program's loop.

#include <atomic>

namespace mimic::tools {

// Sets the stop flag (and records the signal) on SIGINT and SIGTERM.
void InstallStopSignalHandlers();

// The flag; true once a signal came.
const std::atomic<bool>* StopFlag();
// The signal that set it; 0 before one came.
int StopSignal();

// Returns once the flag is set, or after duration_s (0: no limit).
void WaitForStop(double duration_s);

}  // namespace mimic::tools
