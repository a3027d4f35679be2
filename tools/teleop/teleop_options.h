#pragma once
// Options of the teleoperation loop (tools/teleop/teleop_loop.h): the `teleop:` section of the
// config (configs/paper.yaml documents each key) and what the command line sets.

#include <cstdint>

#include "core/config.h"

namespace mimic::tools {

// mimic_teleop --record DIR (docs/teleop.md, "Recording a session"): the writer thread's queue.
struct RecorderOptions {
  // Samples (frames and inertial lines) waiting for the writer thread. A sample that finds the
  // queue full is left out of the recording and counted; the loop never waits for the writer.
  int queue_capacity = 1024;
  // The writer thread's niceness above the loop's (Linux, per thread): encoding PNGs yields
  // the CPU to the estimator and the commands; the queue absorbs what it defers. 0: the same.
  int writer_nice_increment = 5;
};

// The pose the command policy is given (docs/teleop.md, "Command at send time").
struct CommandPredictionOptions {
  // true: the filter's pose predicted to the moment the command is sent plus
  // actuation_delay_s, with the motion model and the inertial samples received since the
  // frame; false: the frame's pose, as the paper does.
  bool enabled = true;
  // From the command leaving to the robot acting on it [s], added to the prediction horizon.
  double actuation_delay_s = 0.0;
};

struct TeleopLoopOptions {
  // A progress line this often (0: none).
  int progress_every_frames = 100;
  // Camera frames expected (for the progress line's "k/N"); 0 when unknown (live).
  std::int64_t expected_frames = 0;
  // Vision has lost the map when this many consecutive frames matched no feature (15: 0.5 s at
  // 30 Hz); the robot is then stopped (tracking_lost) until a frame matches again. 0 disables
  // the rule (inertial-only runs, which never match anything).
  int lost_after_unmatched_frames = 15;
  // At the end of the data (not on a stop request), while a robot is connected, wait at most
  // this long [s] for it to finish its last move (its state reports mode "idle") before the
  // shutdown stop: the user has stopped, the robot should arrive where the user did. 0: stop
  // at once.
  double end_drain_max_s = 15.0;
  // While draining, the link is kept alive and the robot's state looked at this often [s].
  double end_drain_poll_s = 0.02;
  CommandPredictionOptions prediction;
  RecorderOptions record;
};

// Fills the tunables above from the `teleop:` section (progress_every_frames and
// expected_frames come from the command line and the input); throws core::Error naming the
// file and key on a wrong type or an out-of-range value.
TeleopLoopOptions LoadTeleopLoopOptions(const core::ConfigNode& node);

}  // namespace mimic::tools
