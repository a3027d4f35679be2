#pragma once
// mimic_teleop's run: load the config and the input (a dataset, or the
// live sources: a camera and an inertial line stream), build the estimator,
// the robot link (TCP with --robot, a recording link otherwise), the command policy and the
// operator's view, run the teleoperation loop (tools/teleop/teleop_loop.h) over the sensor
// source, and return the run folder, written atomically by the caller (docs/teleop.md,
// docs/run-folder.md).

#include <atomic>
#include <functional>
#include <string>

#include "tools/common/live_source.h"
#include "tools/common/run_folder.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/teleop_loop.h"

namespace mimic::tools::teleop {

// Runs the whole input (a dataset, or the live sources until they end), or until `*stop` (may
// be null) is set or the view's window is closed with q/Esc; the robot is stopped at the end
// either way. `observer` (may be empty) sees every camera frame, after the operator's view.
// Returns the run folder (not yet written). Throws core::Error naming the file or flag on bad
// input (config, dataset, a missing orient0 and no inertial data, a bad robot address, a
// camera or --imu that does not open, a --camera_yaml that does not load, a view that cannot
// be opened), before anything is written.
RunFolder RunTeleop(const TeleopOptions& options, const std::atomic<bool>* stop,
                    const FrameObserver& observer, TeleopOutcome* outcome);

// The final log line: frames, time per frame, commands by kind, frame -> command latency.
std::string OutcomeLine(const TeleopOutcome& outcome, const RunFolder& run);

// Writes `run` into a temporary sibling of `dir`, then renames it into place, so a reader
// never sees a half-written run. An existing `dir` is replaced only when it is a run folder
// (holds trajectory.tum) or empty; anything else is a core::Error.
void WriteRunFolderAtomically(const std::string& dir, const RunFolder& run);
// The same check on `dir` alone, before a run, so that a bad --out fails at once.
void CheckOutputFolder(const std::string& dir);

}  // namespace mimic::tools::teleop
