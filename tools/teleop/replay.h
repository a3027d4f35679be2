#pragma once
// mimic_teleop's command line and its run: load the config and the input (a dataset, or the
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
#include "tools/teleop/teleop_loop.h"

namespace mimic::tools::teleop {

struct TeleopOptions {
  std::string dataset_dir;
  std::string config_file;
  std::string out_dir;
  bool use_inertial = true;  // false: orientation sensor and accelerometer off (vision only)
  bool use_vision = true;    // false: inertial only
  // Paced replay: each sample released at its dataset time relative to the first, as if live.
  bool realtime = false;
  // "tcp://HOST:PORT" of the robot (robot protocol, docs/robot-protocol.md); empty: no robot
  // (the policy still decides and commands.csv records it, through a recording link).
  std::string robot_address;
  TeleopLoopOptions loop;

  // Live sources (docs/live-sources.md), instead of --dataset. The pose is estimated per camera
  // frame, so --imu needs --camera; --camera needs --imu unless the inertial sensors are off.
  std::string camera;       // --camera INDEX|DEVICE|VIDEO (cv::VideoCapture)
  std::string imu;          // --imu udp://HOST:PORT|/dev/tty... (the inertial line format)
  // --camera_yaml FILE: the live camera's calibration (a EuRoC cam0/sensor.yaml). Rule: this
  // file when given, else the config's `camera:` section, else an error naming --camera.
  std::string camera_yaml;
  LiveTimestamps live_timestamps = LiveTimestamps::kArrival;  // --live_timestamps
  double camera_latency_s = 0.0;  // --camera_latency_s: exposure to arrival [s] (arrival stamps)
  double imu_latency_s = 0.0;     // --imu_latency_s: reading to arrival [s] (arrival stamps)
  // Called once the live sources are open (a UDP port bound; port 0 in --imu picks one), before
  // the first sample is read: a sender may start now. Its argument is the bound UDP port (0 for
  // a serial device). Tests use it; mimic_teleop logs the port instead.
  std::function<void(int udp_port)> on_live_ready;

  // The operator's view (docs/teleop.md, "Operator view"): --view, a window; --headless
  // --view_out DIR, a video (DIR/operator.avi) and PNG snapshots (DIR/frame_NNNNNN.png). They
  // override the config's view.sink, video_file and snapshot_dir; the rest of `view:` applies.
  bool view = false;
  bool headless = false;
  std::string view_out;

  bool live() const { return !camera.empty() || !imu.empty(); }
};

// What the tool parsed from its command line; `error` names the bad flag (empty when fine).
struct CommandLine {
  TeleopOptions options;
  bool help = false;
  std::string error;
};
CommandLine ParseCommandLine(int argc, char** argv);
const char* Usage();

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
