// mimic_teleop: the teleoperation pipeline (docs/teleop.md). Replays a dataset through the
// estimator, as fast as possible or in real time (--realtime), or runs it on live sources (a
// camera and an inertial line stream, docs/live-sources.md); hands each frame's pose to the
// robot command policy and, with --robot, to a robot over the robot protocol; shows the
// operator's view (--view, or --headless --view_out DIR); writes the run folder (commands.csv
// included).
//   mimic_teleop --config configs/paper.yaml --out RUN
//                (--dataset DIR [--realtime [--replay_camera_delay_s S]] [--replay_timing stream|recorded]
//                 | --camera SRC [--imu SRC] [--camera_yaml FILE]
//                 [--live_timestamps arrival|sender] [--camera_latency_s S] [--imu_latency_s S])
//                [--robot tcp://HOST:PORT] [--view | --headless --view_out DIR]
//                [--web HOST:PORT [--web_token TOKEN]]
//                [--record DIR] [--no-inertial] [--no-vision] [--progress_every N]
//                [--ros configs/ros.yaml]   (built with -DMIMIC_WITH_ROS=ON; docs/ros.md)
// Exit status 0 on success, 1 when some frame's filter state failed its health check, 2 on bad
// input (naming the flag or file), 128 + the signal's number after SIGINT (130) or SIGTERM
// (143): the robot is stopped and the run folder of what was processed is written first.

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <signal.h>

#include <cstring>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "core/error.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/common/stop_signal.h"
#include "tools/teleop/command_line.h"
#include "tools/teleop/live_source.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"
#ifdef MIMIC_WITH_ROS
#include "ros/estimate_publisher.h"
#include "ros/ros_node.h"
#include "ros/ros_options.h"
#endif

// docs/teleop.md, "Flags", says more about each.
DEFINE_string(dataset, "", "dataset folder (ASL/EuRoC layout with mav0/, or a folder of images)");
DEFINE_string(config, "", "the YAML config, e.g. configs/paper.yaml");
DEFINE_string(out, "", "the run folder to write (an existing run folder or empty folder is replaced)");
DEFINE_bool(realtime, false, "paced replay: each sample at its dataset time, as if live (--dataset only)");
DEFINE_double(replay_camera_delay_s, 0.0, "with --realtime: each frame released this long after its stamp [s]");
DEFINE_string(replay_timing, "stream",
              "replay order: stream (by timestamp) or recorded (a recording's arrival order, exact)");
DEFINE_string(record, "", "write every sample received to this folder, a dataset --dataset replays");
DEFINE_string(camera, "", "live camera instead of --dataset: a device index, device path or video file");
DEFINE_string(imu, "", "live inertial sensors: udp://HOST:PORT or a serial device (/dev/tty...)");
DEFINE_string(camera_yaml, "", "the live camera's calibration, a EuRoC cam0/sensor.yaml");
DEFINE_string(live_timestamps, "arrival",
              "live sample stamps: arrival (when it arrives, minus its latency) or sender");
DEFINE_double(camera_latency_s, 0.0, "arrival stamps: a frame's exposure to its arrival [s]");
DEFINE_double(imu_latency_s, 0.0, "arrival stamps: an inertial reading to its arrival [s]");
DEFINE_string(robot, "", "tcp://HOST:PORT of a robot speaking the robot protocol; empty: none");
DEFINE_string(web, "", "HOST:PORT: serve the operator page with its emergency stop (docs/operator-page.md); empty: none");
DEFINE_string(web_token, "", "with --web: the token the page's stop, resume and streams require");
DEFINE_bool(view, false, "the operator's view in a window");
DEFINE_bool(headless, false, "the operator's view as files in --view_out");
DEFINE_string(view_out, "", "with --headless: the folder of the view's video and snapshots");
// "--no-inertial" and "--no-vision" on the command line: gflags reads '-' in a name as '_'.
DEFINE_bool(no_inertial, false, "orientation sensor, accelerometer and gyroscope off (vision only)");
DEFINE_bool(no_vision, false, "camera measurements off (inertial only)");
DEFINE_bool(smoother, false, "the sliding-window smoother and its consistency monitor beside the filter");
DEFINE_string(ros, "",
              "publish the estimate to ROS 1 with this file's ros_estimate: section "
              "(configs/ros.yaml; docs/ros.md); needs a build with -DMIMIC_WITH_ROS=ON");
DEFINE_int32(progress_every, mimic::tools::TeleopLoopOptions().progress_every_frames,
             "a progress line every N camera frames (0: none)");

namespace {

namespace teleop = mimic::tools::teleop;

// The flags, translated once; throws core::Error naming a flag whose value is not one of its
// words.
teleop::TeleopOptions OptionsFromFlags() {
  teleop::TeleopOptions o;
  o.dataset_dir = FLAGS_dataset;
  o.config_file = FLAGS_config;
  o.out_dir = FLAGS_out;
  o.use_inertial = !FLAGS_no_inertial;
  o.use_vision = !FLAGS_no_vision;
  o.realtime = FLAGS_realtime;
  o.replay_camera_delay_s = FLAGS_replay_camera_delay_s;
  o.replay_timing = teleop::ParseReplayTiming(FLAGS_replay_timing, "--replay_timing");
  o.record_dir = FLAGS_record;
  o.smoother = FLAGS_smoother;
  o.robot_address = FLAGS_robot;
  o.loop.progress_every_frames = FLAGS_progress_every;
  o.camera = FLAGS_camera;
  o.imu = FLAGS_imu;
  o.camera_yaml = FLAGS_camera_yaml;
  o.live_timestamps = mimic::tools::ParseLiveTimestamps(FLAGS_live_timestamps, "--live_timestamps");
  o.camera_latency_s = FLAGS_camera_latency_s;
  o.imu_latency_s = FLAGS_imu_latency_s;
  o.view = FLAGS_view;
  o.headless = FLAGS_headless;
  o.view_out = FLAGS_view_out;
  o.web_address = FLAGS_web;
  o.web_token = FLAGS_web_token;
  return o;
}

// The options from the command line, or the exit status when the program ends now.
std::optional<int> ReadCommandLine(int argc, char** argv, teleop::TeleopOptions* options) {
  if (const auto status = mimic::tools::ParseFlags(teleop::Usage(), &argc, &argv)) return status;
  std::string problem;
  try {
    *options = OptionsFromFlags();
    teleop::LiveFlagsGiven given;
    given.timestamps = mimic::tools::FlagGiven("live_timestamps");
    given.latency =
        mimic::tools::FlagGiven("camera_latency_s") || mimic::tools::FlagGiven("imu_latency_s");
    given.replay_timing = mimic::tools::FlagGiven("replay_timing");
    given.camera_delay = mimic::tools::FlagGiven("replay_camera_delay_s");
    problem = teleop::CheckTeleopOptions(*options, given);
  } catch (const mimic::core::Error& e) {
    problem = e.what();
  }
  if (problem.empty()) return std::nullopt;
  std::cerr << problem << "\nusage: " << teleop::Usage() << "\n";
  return mimic::tools::kExitBadInput;
}

// The shell's convention for "ended by signal N".
constexpr int kExitSignalBase = 128;

// mimic_teleop --ros: the estimate to ROS (docs/ros.md), an observer of every frame; absent
// without --ros. Refused (core::Error naming --ros) in a build without ROS.
class EstimateToRos {
 public:
  explicit EstimateToRos(const std::string& config_file) {
    if (config_file.empty()) return;
#ifdef MIMIC_WITH_ROS
    try {
      options_ = mimic::ros_bridge::LoadRosEstimateConfig(config_file);
    } catch (const mimic::core::Error& e) {
      throw mimic::core::Error(std::string("--ros: ") + e.what());
    }
    mimic::ros_bridge::StartRosNode(options_.node, "--ros");
    node_ = std::make_unique<ros::NodeHandle>();
    publisher_ = std::make_unique<mimic::ros_bridge::RosEstimatePublisher>(options_, *node_);
#else
    throw mimic::core::Error(
        "--ros: this mimic_teleop was built without ROS (cmake -DMIMIC_WITH_ROS=ON; docs/ros.md)");
#endif
  }
  ~EstimateToRos() { Close(); }

  // The robot's frame in ROS, once the config is resolved (static TF world -> robot frame).
  void PublishRobotFrame([[maybe_unused]] const Eigen::Vector3d& p_W_WE_m) {
#ifdef MIMIC_WITH_ROS
    if (publisher_) publisher_->PublishRobotFrame(p_W_WE_m);
#endif
  }

  teleop::FrameObserver observer() {
#ifdef MIMIC_WITH_ROS
    if (publisher_) return [this](teleop::FrameView& view) { publisher_->OnFrame(view); };
#endif
    return {};
  }

  // Publishes what is queued and leaves ROS. Idempotent.
  void Close() {
#ifdef MIMIC_WITH_ROS
    if (!publisher_) return;
    publisher_->Close();
    const mimic::ros_bridge::EstimatePublisherStats s = publisher_->stats();
    LOG(INFO) << "--ros: " << s.poses_published << " poses, " << s.paths_published << " paths, "
              << s.maps_published << " maps, " << s.diagnostics_published
              << " diagnostics published; " << s.frames_dropped << " frames dropped, "
              << s.frames_without_state << " without a state";
    publisher_.reset();
    node_.reset();
    mimic::ros_bridge::StopRosNode(options_.node);
#endif
  }

 private:
#ifdef MIMIC_WITH_ROS
  mimic::ros_bridge::RosEstimateOptions options_;
  std::unique_ptr<ros::NodeHandle> node_;
  std::unique_ptr<mimic::ros_bridge::RosEstimatePublisher> publisher_;
#endif
};

}  // namespace

int main(int argc, char** argv) {
  using mimic::tools::kExitBadInput;
  using mimic::tools::kExitFailure;
  using mimic::tools::kExitOk;
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  teleop::TeleopOptions options;
  if (const auto status = ReadCommandLine(argc, argv, &options)) return *status;
  try {
    teleop::CheckOutputFolder(options.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "--out: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::unique_ptr<EstimateToRos> to_ros;
  try {
    to_ros = std::make_unique<EstimateToRos>(FLAGS_ros);
  } catch (const mimic::core::Error& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  mimic::tools::InstallStopSignalHandlers();
  // A robot that goes away must not kill the client with SIGPIPE (the link reconnects).
  signal(SIGPIPE, SIG_IGN);
  teleop::TeleopOutcome outcome;
  mimic::tools::RunFolder run;
  try {
    teleop::TeleopPipeline pipeline(teleop::ResolveTeleopConfig(options), mimic::tools::StopFlag());
    to_ros->PublishRobotFrame(pipeline.config().app.robot.p_W_WE_m);
    run = pipeline.Run(to_ros->observer(), &outcome);
  } catch (const mimic::core::Error& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  to_ros->Close();
  try {
    teleop::WriteRunFolderAtomically(options.out_dir, run);
  } catch (const std::exception& e) {
    std::cerr << "--out " << options.out_dir << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  LOG(INFO) << teleop::OutcomeLine(outcome, run) << " -> " << options.out_dir;
  if (outcome.ended == teleop::LoopEnd::kStopRequested) {
    const int signal_number = mimic::tools::StopSignal();
    LOG(INFO) << "stopped by signal " << signal_number << " (" << strsignal(signal_number)
              << "): robot stopped, run folder written";
    return kExitSignalBase + signal_number;
  }
  return outcome.unhealthy_frames > 0 || outcome.starved_streams > 0 ? kExitFailure : kExitOk;
}
