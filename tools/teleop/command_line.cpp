#include "tools/teleop/command_line.h"

#include <cmath>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "robot/link_options.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

const char* Usage() {
  return "mimic_teleop --config configs/paper.yaml --out RUN\n"
         "             (--dataset DIR [--realtime]\n"
         "              | --camera INDEX|DEVICE|VIDEO [--imu udp://HOST:PORT|/dev/tty...]\n"
         "                [--camera_yaml FILE] [--live_timestamps arrival|sender]\n"
         "                [--camera_latency_s S] [--imu_latency_s S])\n"
         "             [--robot tcp://HOST:PORT] [--view | --headless --view_out DIR]\n"
         "             [--no-inertial] [--no-vision] [--smoother] [--progress_every N]\n"
         "  exit status: 0 done; 1 some frame's filter failed its health check; 2 bad input;\n"
         "  130 / 143 stopped by SIGINT / SIGTERM (robot stopped, run folder written)";
}

namespace {

bool TakeValue(int argc, char** argv, int* i, const std::string& arg, const std::string& name,
               std::string* value, std::string* error) {
  const std::string flag = "--" + name;
  if (arg == flag) {
    if (*i + 1 >= argc) {
      *error = flag + ": needs a value";
      return true;
    }
    *value = argv[++*i];
    return true;
  }
  if (arg.rfind(flag + "=", 0) == 0) {
    *value = arg.substr(flag.size() + 1);
    return true;
  }
  return false;
}

// A latency flag's value: finite seconds >= 0; false (and *error naming the flag) otherwise.
bool ParseLatency(const std::string& flag, const std::string& text, double* value, std::string* error) {
  if (text.empty()) return true;
  std::size_t used = 0;
  try {
    *value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(*value) || *value < 0.0) {
    *error = flag + ": '" + text + "' is not a latency in seconds >= 0";
    return false;
  }
  return true;
}

// The first problem with the input flags (dataset or live sources), or "".
std::string CheckInputFlags(const TeleopOptions& o, bool timestamps_given, bool latency_given) {
  if (o.live()) {
    if (!o.dataset_dir.empty()) {
      return std::string(o.camera.empty() ? "--imu" : "--camera") +
             ": a live source and --dataset exclude each other (replay a dataset, or run live)";
    }
    if (o.camera.empty()) {
      return "--imu: needs --camera (the pose is estimated per camera frame)";
    }
    if (o.realtime) return "--realtime: only with --dataset (live sources are real time)";
    return "";
  }
  if (!o.camera_yaml.empty()) return "--camera_yaml: only with --camera (a dataset brings its cam0/sensor.yaml)";
  if (timestamps_given) return "--live_timestamps: only with --camera / --imu";
  if (latency_given) return "--camera_latency_s / --imu_latency_s: only with --camera / --imu";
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

}  // namespace

CommandLine ParseCommandLine(int argc, char** argv) {
  CommandLine cl;
  TeleopOptions& o = cl.options;
  std::string progress, timestamps, camera_latency, imu_latency;
  for (int i = 1; i < argc && cl.error.empty(); ++i) {
    const std::string arg = argv[i];
    if (TakeValue(argc, argv, &i, arg, "dataset", &o.dataset_dir, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "config", &o.config_file, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "out", &o.out_dir, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "robot", &o.robot_address, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "progress_every", &progress, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "camera", &o.camera, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "imu", &o.imu, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "camera_yaml", &o.camera_yaml, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "live_timestamps", &timestamps, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "camera_latency_s", &camera_latency, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "imu_latency_s", &imu_latency, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "view_out", &o.view_out, &cl.error)) continue;
    if (arg == "--no-inertial") {
      o.use_inertial = false;
    } else if (arg == "--no-vision") {
      o.use_vision = false;
    } else if (arg == "--realtime") {
      o.realtime = true;
    } else if (arg == "--smoother") {
      o.smoother = true;
    } else if (arg == "--headless") {
      o.headless = true;
    } else if (arg == "--view") {
      o.view = true;
    } else if (arg == "--help" || arg == "-h") {
      cl.help = true;
    } else {
      cl.error = "unexpected argument '" + arg + "'";
    }
  }
  if (!cl.error.empty() || cl.help) return cl;
  if (!progress.empty()) {
    std::size_t used = 0;
    try {
      o.loop.progress_every_frames = std::stoi(progress, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != progress.size() || o.loop.progress_every_frames < 0) {
      cl.error = "--progress_every: '" + progress + "' is not a frame count >= 0";
      return cl;
    }
  }
  if (!timestamps.empty()) {
    try {
      o.live_timestamps = ParseLiveTimestamps(timestamps, "--live_timestamps");
    } catch (const core::Error& e) {
      cl.error = e.what();
      return cl;
    }
  }
  if (!ParseLatency("--camera_latency_s", camera_latency, &o.camera_latency_s, &cl.error) ||
      !ParseLatency("--imu_latency_s", imu_latency, &o.imu_latency_s, &cl.error)) {
    return cl;
  }
  cl.error = CheckInputFlags(o, !timestamps.empty(), !camera_latency.empty() || !imu_latency.empty());
  if (cl.error.empty()) cl.error = CheckViewFlags(o);
  if (!cl.error.empty()) return cl;
  if (o.config_file.empty()) {
    cl.error = "--config: required (e.g. configs/paper.yaml)";
  } else if (o.out_dir.empty()) {
    cl.error = "--out: required (the run folder to write)";
  } else if (!o.use_inertial && !o.use_vision) {
    cl.error = "--no-inertial and --no-vision together leave nothing to estimate with";
  } else if (!o.robot_address.empty()) {
    robot::RobotAddress address;
    std::string why;
    if (!robot::ParseRobotAddress(o.robot_address, &address, &why)) {
      cl.error = "--robot " + o.robot_address + ": " + why;
    } else if (address.port <= 0) {
      cl.error = "--robot " + o.robot_address + ": needs the robot's port (not 0)";
    }
  }
  return cl;
}

}  // namespace mimic::tools::teleop
