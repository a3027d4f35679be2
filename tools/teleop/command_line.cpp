#include "tools/teleop/command_line.h"

#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/number_format.h"
#include "core/error.h"
#include "robot/link_options.h"
#include "tools/teleop/web_options.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

const char* Usage() {
  return "mimic_teleop --config configs/paper.yaml --out RUN\n"
         "             (--dataset DIR [--realtime [--replay_camera_delay_s S]]\n"
         "                            [--replay_timing stream|recorded]\n"
         "              | --camera INDEX|DEVICE|VIDEO [--imu udp://HOST:PORT|/dev/tty...]\n"
         "                [--camera_yaml FILE] [--live_timestamps arrival|sender]\n"
         "                [--camera_latency_s S] [--imu_latency_s S])\n"
         "             [--robot tcp://HOST:PORT] [--view | --headless --view_out DIR]\n"
         "             [--web HOST:PORT [--web_token TOKEN]]\n"
         "             [--record DIR] [--no-inertial] [--no-vision] [--smoother] [--progress_every N]\n"
         "  exit status: 0 done; 1 some frame's filter failed its health check, or a live\n"
         "  stream starved (dropped more samples as late or off its clock than it delivered); 2 bad input;\n"
         "  130 / 143 stopped by SIGINT / SIGTERM (robot stopped, run folder written)";
}

ReplayTiming ParseReplayTiming(const std::string& text, const std::string& what) {
  if (text == "stream") return ReplayTiming::kStream;
  if (text == "recorded") return ReplayTiming::kRecorded;
  throw core::Error(what + ": '" + text + "' is not a replay timing (stream | recorded)");
}

namespace {

// A latency [s] must be >= 0 (gflags has checked that it is a finite number).
std::string CheckLatency(const std::string& flag, double value_s) {
  if (value_s >= 0.0) return "";
  return flag + ": '" + core::FormatExact(value_s) + "' is not a latency in seconds >= 0";
}

// The first problem with the input flags (dataset or live sources), or "".
std::string CheckInputFlags(const TeleopOptions& o, const LiveFlagsGiven& given) {
  if (o.live()) {
    if (!o.dataset_dir.empty()) {
      return std::string(o.camera.empty() ? "--imu" : "--camera") +
             ": a live source and --dataset exclude each other (replay a dataset, or run live)";
    }
    if (o.camera.empty()) {
      return "--imu: needs --camera (the pose is estimated per camera frame)";
    }
    if (o.realtime) return "--realtime: only with --dataset (live sources are real time)";
    if (given.replay_timing) return "--replay_timing: only with --dataset (a replay)";
    return "";
  }
  if (o.replay_timing == ReplayTiming::kRecorded && o.realtime) {
    return "--replay_timing recorded: not with --realtime (the recorded order is replayed as fast as possible)";
  }
  if (given.camera_delay && !o.realtime) return "--replay_camera_delay_s: only with --realtime";
  if (!o.camera_yaml.empty()) return "--camera_yaml: only with --camera (a dataset brings its cam0/sensor.yaml)";
  if (given.timestamps) return "--live_timestamps: only with --camera / --imu";
  if (given.latency) return "--camera_latency_s / --imu_latency_s: only with --camera / --imu";
  if (o.dataset_dir.empty()) {
    return "--dataset: required (a dataset folder with mav0/, or a folder of images), or --camera "
           "and --imu for live sources";
  }
  return "";
}

std::string CheckViewFlags(const TeleopOptions& o) {
  if (o.view && o.headless) return "--view and --headless: one or the other (a window, or files)";
  if (o.headless && o.view_out.empty()) return "--headless: needs --view_out DIR (where the video and snapshots go)";
  if (!o.view_out.empty() && !o.headless) return "--view_out: only with --headless";
  if (!o.view_out.empty() && fs::exists(o.view_out) && !fs::is_directory(o.view_out)) {
    return "--view_out " + o.view_out + ": exists and is not a folder";
  }
  return "";
}

// --web's address parses (HOST:PORT), and --web_token needs --web.
std::string CheckWebFlags(const TeleopOptions& o) {
  if (o.web_address.empty()) return o.web_token.empty() ? "" : "--web_token: only with --web HOST:PORT";
  try {
    WebOptions web;
    ParseWebAddress(o.web_address, "--web", &web);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

std::string CheckTeleopOptions(const TeleopOptions& o, const LiveFlagsGiven& given) {
  if (o.loop.progress_every_frames < 0) {
    return "--progress_every: " + std::to_string(o.loop.progress_every_frames) +
           " is not a frame count >= 0";
  }
  for (const std::string& problem : {CheckLatency("--camera_latency_s", o.camera_latency_s),
                                     CheckLatency("--imu_latency_s", o.imu_latency_s),
                                     CheckLatency("--replay_camera_delay_s", o.replay_camera_delay_s),
                                     CheckInputFlags(o, given), CheckViewFlags(o),
                                     CheckWebFlags(o)}) {
    if (!problem.empty()) return problem;
  }
  if (o.config_file.empty()) return "--config: required (e.g. configs/paper.yaml)";
  if (o.out_dir.empty()) return "--out: required (the run folder to write)";
  if (!o.record_dir.empty() && (fs::absolute(o.record_dir).lexically_normal() ==
                                fs::absolute(o.out_dir).lexically_normal())) {
    return "--record " + o.record_dir + ": the same folder as --out (the recording and the run folder are two)";
  }
  if (!o.use_inertial && !o.use_vision) {
    return "--no-inertial and --no-vision together leave nothing to estimate with";
  }
  if (o.robot_address.empty()) return "";
  robot::RobotAddress address;
  std::string why;
  if (!robot::ParseRobotAddress(o.robot_address, &address, &why)) {
    return "--robot " + o.robot_address + ": " + why;
  }
  if (address.port <= 0) return "--robot " + o.robot_address + ": needs the robot's port (not 0)";
  return "";
}

}  // namespace mimic::tools::teleop
