#pragma once
// mimic_teleop's options (docs/teleop.md, "Flags"): what to run on (a dataset, or the live
// sources), the robot, pacing, the operator's view. The flags themselves are gflags, defined in
// tools/teleop/main.cpp and translated once into TeleopOptions; checked here for what the
// options alone can tell; the run checks the rest against the config (teleop_config.h,
// pipeline.h).

#include <functional>
#include <string>

#include "tools/teleop/live_source.h"
#include "tools/teleop/teleop_options.h"

namespace mimic::tools::teleop {

// The order a dataset is replayed in (--replay_timing).
enum class ReplayTiming {
  kStream,    // by timestamp (core::SensorStream's order: at equal stamps inertial first)
  kRecorded,  // a recording's: the order its run received the samples (docs/teleop.md, "Exact replay")
};
// "stream" / "recorded"; throws core::Error naming `what` on anything else.
ReplayTiming ParseReplayTiming(const std::string& text, const std::string& what);

struct TeleopOptions {
  std::string dataset_dir;
  std::string config_file;
  std::string out_dir;
  bool use_inertial = true;  // false: orientation sensor and accelerometer off (vision only)
  bool use_vision = true;    // false: inertial only
  // Paced replay: each sample released at its dataset time relative to the first, as if live.
  bool realtime = false;
  // --replay_camera_delay_s: with --realtime, each frame released this long after its stamp
  // (a simulated camera latency) [s].
  double replay_camera_delay_s = 0.0;
  ReplayTiming replay_timing = ReplayTiming::kStream;  // --replay_timing (--dataset only)
  // --record DIR: every sample received written to DIR, a dataset (session_recorder.h); empty:
  // none.
  std::string record_dir;
  // --smoother: the sliding-window smoother and consistency monitor in a thread beside the
  // filter (the config's `smoother:` section; docs/smoother.md); its verdict slows or stops
  // the robot, and the run folder gets consistency.csv and smoother.csv.
  bool smoother = false;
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

  // The operator page (docs/operator-page.md): --web HOST:PORT serves it (port 0: a free one, given to
  // on_web_ready and logged); --web_token the token its stop, resume and streams require (on a
  // non-loopback host one is generated and logged when none is given). The config's `web:`
  // section holds the rest.
  std::string web_address;
  std::string web_token;
  // Called once the page is listening, before the first sample: its port and its address (with
  // the token). Tests use it; mimic_teleop logs the address instead.
  std::function<void(int port, const std::string& url)> on_web_ready;

  bool live() const { return !camera.empty() || !imu.empty(); }
};

// Which of the live-only flags were given with the options: refused with --dataset even when
// they restate their defaults.
struct LiveFlagsGiven {
  bool timestamps = false;  // --live_timestamps
  bool latency = false;     // --camera_latency_s or --imu_latency_s
  bool replay_timing = false;  // --replay_timing (a replay-only flag, refused live)
  bool camera_delay = false;   // --replay_camera_delay_s (--realtime only)
};

// The first problem with the options that they alone can tell (flags that exclude or need each
// other, a required flag missing, a latency or frame count out of range, a bad --robot
// address), as a message naming the flag; "" when there is none.
std::string CheckTeleopOptions(const TeleopOptions& options, const LiveFlagsGiven& given);

// The synopsis --help prints.
const char* Usage();

}  // namespace mimic::tools::teleop
