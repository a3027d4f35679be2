#include "tools/teleop/replay.h"

#include <glog/logging.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "backend/estimator.h"
#include "core/ahrs.h"
#include "core/camera.h"
#include "core/camera_calibration.h"
#include "core/config.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/sensor_stream.h"
#include "core/time.h"
#include "robot/command_policy.h"
#include "robot/link_options.h"
#include "robot/policy_options.h"
#include "robot/recording_robot_link.h"
#include "robot/robot_commander.h"
#include "robot/tcp_robot_link.h"
#include "tools/common/app_config.h"
#include "tools/common/dataset_input.h"
#include "tools/common/inertial_line_source.h"
#include "tools/common/live_camera_source.h"
#include "tools/common/live_source.h"
#include "tools/teleop/operator_view.h"
#include "tools/teleop/paced_source.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

namespace {

// The name this client gives in its hello (docs/robot-protocol.md).
constexpr char kClientName[] = "mimic_teleop";
// The operator view's video inside --view_out (the PNG snapshots go beside it).
constexpr char kViewVideoFile[] = "operator.avi";

std::vector<MapFeature> MapOf(const backend::Estimator& estimator) {
  std::vector<MapFeature> map;
  for (const backend::MapPointReport& p : estimator.MapPoints()) {
    MapFeature f;
    f.id = p.id;
    f.p_W_m = p.p_W_m;
    f.P_p_W_m2 = 0.5 * (p.P_p_W_m2 + p.P_p_W_m2.transpose());
    f.known = p.known;
    f.first_frame = p.first_frame;
    f.promoted_frame = p.promoted_frame;
    f.p_W_at_promotion_m = p.p_W_at_promotion_m;
    f.tag = p.tag;
    f.first_uv_px = p.first_uv_px;
    map.push_back(f);
  }
  return map;
}

// The link options of the config with --robot's address; a core::Error naming --robot when
// they do not hold together.
robot::LinkOptions LinkOptionsFor(const TeleopOptions& options, const AppConfig& config) {
  robot::LinkOptions link = config.robot.link;
  link.address = options.robot_address;
  const std::string problem = robot::ValidateLinkOptions(link);
  if (!problem.empty()) throw core::Error("--robot " + options.robot_address + ": " + problem);
  return link;
}

void AddLatency(const std::string& prefix, const robot::LatencySummary& s,
                std::vector<std::pair<std::string, double>>* numbers) {
  numbers->emplace_back(prefix + "_count", static_cast<double>(s.count));
  numbers->emplace_back(prefix + "_mean_ms", s.mean_ms);
  numbers->emplace_back(prefix + "_p99_ms", s.p99_ms);
  numbers->emplace_back(prefix + "_max_ms", s.max_ms);
}

}  // namespace

namespace {

// What the loop reads, from a dataset or from the live sources.
struct Input {
  core::CameraCalibration camera;
  std::optional<core::SensorStream> stream;       // --dataset
  std::unique_ptr<PacedSource> paced;             // --dataset --realtime
  std::unique_ptr<LiveSensorSource> live;         // --camera [--imu]
  std::int64_t expected_frames = 0;               // 0: unknown (live)
  std::string orientation_source;                 // orient0, ahrs, live, none
  std::string description;                        // the dataset, or the live sources
  int udp_port = 0;                               // live UDP: the port bound
};

// The replayed dataset as a stream (the AHRS standing in where it has no orient0).
void OpenDataset(const TeleopOptions& options, const AppConfig& config,
                 const backend::FilterOptions& filter, bool need_orientation,
                 const std::atomic<bool>* stop, Input* input) {
  core::Dataset dataset = LoadInputDataset(options.dataset_dir, config);
  input->camera = config.camera ? *config.camera : dataset.camera;
  input->orientation_source = dataset.has_orientation() ? "orient0" : "none";
  if (need_orientation && !dataset.has_orientation()) {
    if (dataset.inertial.empty()) {
      core::ThrowFileError(options.dataset_dir, "no mav0/orient0 and no imu0 samples to run the AHRS on");
    }
    dataset.orientation = core::RunAhrs(dataset.inertial, config.ahrs);
    input->orientation_source = "ahrs";
    LOG(INFO) << "no orient0: AHRS on imu0 stands in (" << dataset.orientation.size() << " samples)";
  }
  core::SensorStreamOptions stream_options;
  stream_options.include_orientation = need_orientation;
  stream_options.include_inertial = filter.sensors.use_accelerometer || filter.sensors.use_gyroscope;
  input->stream.emplace(core::SensorStream::FromDataset(dataset, stream_options));
  input->expected_frames = static_cast<std::int64_t>(dataset.frames.size());
  input->description = options.dataset_dir;
  if (options.realtime) input->paced = std::make_unique<PacedSource>(&*input->stream, stop);
}

// The live camera's calibration: --camera_yaml when given, else the config's `camera:`.
core::CameraCalibration LiveCameraCalibration(const TeleopOptions& options, const AppConfig& config) {
  if (!options.camera_yaml.empty()) {
    if (!fs::is_regular_file(options.camera_yaml)) {
      throw core::Error("--camera_yaml " + options.camera_yaml + ": no such file");
    }
    try {
      return core::LoadCameraCalibration(core::ConfigFile::Open(options.camera_yaml).Root());
    } catch (const core::Error& e) {
      throw core::Error("--camera_yaml " + options.camera_yaml + ": " + e.what());
    }
  }
  if (config.camera) return *config.camera;
  throw core::Error("--camera " + options.camera + ": no calibration for it; give --camera_yaml FILE " +
                    "(a EuRoC cam0/sensor.yaml) or a camera: section in " + config.file);
}

void OpenLive(const TeleopOptions& options, const AppConfig& config, bool need_inertial, Input* input) {
  if (need_inertial && options.imu.empty()) {
    throw core::Error("--camera " + options.camera + ": the config's inertial sensors are on; give --imu " +
                      "udp://HOST:PORT or a serial device (or --no-inertial for vision only)");
  }
  input->camera = LiveCameraCalibration(options, config);
  std::vector<std::unique_ptr<LiveProducer>> producers;
  LiveCameraOptions camera;
  camera.source = options.camera;
  camera.latency_s = options.camera_latency_s;
  camera.timestamps = options.live_timestamps;
  try {
    producers.push_back(std::make_unique<LiveCameraProducer>(
        camera, cv::Size(input->camera.width_px, input->camera.height_px)));
  } catch (const core::Error& e) {
    throw core::Error(std::string("--camera: ") + e.what());
  }
  if (!options.imu.empty()) {
    InertialLineOptions imu;
    imu.source = options.imu;
    imu.latency_s = options.imu_latency_s;
    imu.timestamps = options.live_timestamps;
    try {
      auto producer = std::make_unique<InertialLineProducer>(imu);
      input->udp_port = producer->bound_port();
      producers.push_back(std::move(producer));
    } catch (const core::Error& e) {
      throw core::Error(std::string("--imu: ") + e.what());
    }
  }
  LiveMergeOptions merge;
  // Arrival stamps: a video file (or a camera) starts with the inertial stream, so that both
  // begin at the same moment; sender stamps need no such hold (the merge orders by stamp).
  merge.start_camera_with_inertial = !options.imu.empty() && options.live_timestamps == LiveTimestamps::kArrival;
  input->live = std::make_unique<LiveSensorSource>(std::move(producers), merge);
  input->orientation_source = options.imu.empty() ? "none" : "live";
  input->description = "camera " + options.camera + (options.imu.empty() ? "" : ", imu " + options.imu);
  LOG(INFO) << "live: " << input->description << " (" << ToString(options.live_timestamps) << " timestamps"
            << (input->udp_port > 0 ? ", UDP port " + std::to_string(input->udp_port) : std::string()) << ")";
}

// The live source as the loop's source: waits in slices, so that a stop request (a signal)
// ends a wait for data that does not come.
class LiveLoopSource final : public core::SensorSource {
 public:
  LiveLoopSource(LiveSensorSource* live, const std::atomic<bool>* stop) : live_(live), stop_(stop) {}
  bool Next(core::SensorSample* out) override {
    while (true) {
      switch (live_->NextFor(out, kLiveStopPoll_s)) {
        case LiveSensorSource::Poll::kSample: return true;
        case LiveSensorSource::Poll::kEnd: return false;
        case LiveSensorSource::Poll::kTimeout: break;
      }
      if (stop_ != nullptr && stop_->load()) return false;
    }
  }

 private:
  // How often a wait for the next live sample looks at the stop flag [s].
  static constexpr double kLiveStopPoll_s = 0.05;
  LiveSensorSource* live_;
  const std::atomic<bool>* stop_;
};

// The view's options: the config's `view:` section, its sink and outputs overridden by --view
// or --headless --view_out. nullopt when there is no view.
std::optional<OperatorViewOptions> ViewOptionsFor(const TeleopOptions& options, const AppConfig& config) {
  OperatorViewOptions view = config.view;
  if (options.view) {
    view.sink = ViewSink::kWindow;
  } else if (options.headless) {
    view.sink = ViewSink::kHeadless;
    view.video_file = (fs::path(options.view_out) / kViewVideoFile).string();
    view.snapshot_dir = options.view_out;
  }
  if (view.sink == ViewSink::kNone) return std::nullopt;
  return view;
}

// The flag (or config section) an error of the view is about.
std::string ViewFlag(const TeleopOptions& options, const AppConfig& config) {
  if (options.view) return "--view";
  if (options.headless) return "--view_out " + options.view_out;
  return config.file + " view";
}

void AddLiveStats(const LiveSensorSource& live, RunFolder* run) {
  for (const LiveSourceStats& s : live.Stats()) {
    const std::string prefix = s.name.rfind("camera", 0) == 0 ? "live_camera" : "live_imu";
    auto& n = run->summary.numbers;
    n.emplace_back(prefix + "_received", static_cast<double>(s.received));
    n.emplace_back(prefix + "_delivered", static_cast<double>(s.delivered));
    n.emplace_back(prefix + "_dropped_full", static_cast<double>(s.dropped_full));
    n.emplace_back(prefix + "_late", static_cast<double>(s.late));
    n.emplace_back(prefix + "_malformed", static_cast<double>(s.malformed));
    LOG(INFO) << s.name << ": received " << s.received << ", delivered " << s.delivered << ", dropped "
              << s.dropped_full << " (queue full), " << s.late << " late, " << s.malformed << " malformed";
  }
}

void AddSmootherStats(const backend::smoother::BackgroundSmoother& smoother,
                      const TeleopOutcome& outcome, RunFolder* run) {
  const backend::smoother::BackgroundSmootherStats stats = smoother.stats();
  auto& n = run->summary.numbers;
  double solve_ms_sum = 0.0, solve_ms_max = 0.0;
  for (const auto& u : *run->smoother_updates) {
    solve_ms_sum += u.solve.solve_ms;
    solve_ms_max = std::max(solve_ms_max, u.solve.solve_ms);
  }
  const int updates = static_cast<int>(run->smoother_updates->size());
  n.emplace_back("smoother_keyframes", static_cast<double>(stats.keyframes));
  n.emplace_back("smoother_deferred_frames", static_cast<double>(stats.deferred_frames));
  n.emplace_back("smoother_dropped_keyframes", static_cast<double>(stats.dropped_keyframes));
  n.emplace_back("smoother_updates", static_cast<double>(updates));
  n.emplace_back("smoother_updates_per_s", outcome.wall_s > 0.0 ? updates / outcome.wall_s : 0.0);
  n.emplace_back("smoother_solve_ms_mean", updates > 0 ? solve_ms_sum / updates : 0.0);
  n.emplace_back("smoother_solve_ms_max", solve_ms_max);
  n.emplace_back("smoother_busy_s", stats.worker_busy_s);
  n.emplace_back("doubtful_frames", static_cast<double>(outcome.doubtful_frames));
  n.emplace_back("inconsistent_frames", static_cast<double>(outcome.inconsistent_frames));
  // The first keyframe the monitor judged inconsistent (s after the first frame), and the
  // first frame the robot's health was inconsistent at, when the verdict reached it; -1 when
  // never.
  const core::Timestamp_ns t0_ns = run->trajectory.front().t_ns;
  double first_inconsistent_s = -1.0;
  const auto& reports = *run->consistency;
  for (const auto& r : reports) {
    if (r.level == backend::smoother::ConsistencyLevel::kInconsistent) {
      first_inconsistent_s = core::NanosecondsToSeconds(r.t_ns - t0_ns);
      break;
    }
  }
  n.emplace_back("first_inconsistent_s", first_inconsistent_s);
  n.emplace_back("first_inconsistent_frame_s",
                 outcome.first_inconsistent_frame_t_ns
                     ? core::NanosecondsToSeconds(*outcome.first_inconsistent_frame_t_ns - t0_ns)
                     : -1.0);
  run->summary.text.emplace_back(
      "final_consistency",
      reports.empty() ? "none" : backend::smoother::ToString(reports.back().level));
}

}  // namespace

RunFolder RunTeleop(const TeleopOptions& options, const std::atomic<bool>* stop,
                    const FrameObserver& observer, TeleopOutcome* outcome) {
  AppConfig config = LoadAppConfig(options.config_file);

  backend::FilterOptions filter = config.filter;
  filter.sensors.use_orientation = filter.sensors.use_orientation && options.use_inertial;
  filter.sensors.use_accelerometer = filter.sensors.use_accelerometer && options.use_inertial;
  filter.sensors.use_gyroscope = filter.sensors.use_gyroscope && options.use_inertial;
  filter.sensors.use_vision = filter.sensors.use_vision && options.use_vision;
  const bool need_orientation = filter.sensors.use_orientation || filter.sensors.use_accelerometer ||
                                filter.sensors.use_gyroscope;

  // Everything that can fail on bad input is opened before the run, the view last (it creates
  // files), so that a bad flag leaves nothing behind.
  Input input;
  if (options.live()) {
    OpenLive(options, config, need_orientation, &input);
  } else {
    OpenDataset(options, config, filter, need_orientation, stop, &input);
  }
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(input.camera);

  // The robot: over TCP, or a recording link that keeps what would have left.
  const robot::CommandLimits limits = robot::PolicyCommandLimits(config.robot);
  std::unique_ptr<robot::RobotLink> link;
  if (!options.robot_address.empty()) {
    link = std::make_unique<robot::TcpRobotLink>(LinkOptionsFor(options, config), limits,
                                                 kClientName);
    LOG(INFO) << "robot link to " << options.robot_address;
  } else {
    link = std::make_unique<robot::RecordingRobotLink>(limits);
  }
  robot::RobotCommander commander(config.robot, link.get(), /*log=*/nullptr);

  backend::Estimator estimator(filter, config.frontend, *camera, filter.q_IS);
  TeleopLoopOptions loop = config.teleop;
  loop.progress_every_frames = options.loop.progress_every_frames;
  loop.expected_frames = input.expected_frames;
  if (!filter.sensors.use_vision) loop.lost_after_unmatched_frames = 0;

  std::unique_ptr<AsyncOperatorView> view;
  std::string view_sink = "none";
  if (const std::optional<OperatorViewOptions> view_options = ViewOptionsFor(options, config)) {
    view_sink = view_options->sink == ViewSink::kWindow ? "window" : "headless";
    try {
      view = std::make_unique<AsyncOperatorView>(*view_options,
                                                 cv::Size(input.camera.width_px, input.camera.height_px));
    } catch (const core::Error& e) {
      throw core::Error(ViewFlag(options, config) + ": " + e.what());
    }
    LOG(INFO) << "operator view: "
              << (view_options->sink == ViewSink::kWindow
                      ? "window '" + view_options->window_name + "'"
                      : view_options->video_file + " + snapshots in " + view_options->snapshot_dir);
  }
  std::string view_error;
  const FrameObserver frame_observer = [&](FrameView& frame) {
    if (view && view_error.empty()) {
      try {
        OperatorViewFrame shown;
        shown.image = frame.frame->image;  // shared, not copied: the loop never writes into it
        shown.result = *frame.result;
        shown.map_points = frame.estimator->MapPoints();
        shown.health = frame.health;  // the policy's verdict, the consistency monitor's included
        if (frame.robot_state) {
          const robot::RobotStateMessage& r = frame.robot_state->reported;
          shown.p_W_robot_m = robot::RobotPositionInW(Eigen::Vector2d(r.x_m, r.y_m), config.robot);
        }
        view->Submit(std::move(shown));
        if (view->quit_requested()) {
          LOG(INFO) << "operator view closed (q / Esc): stopping";
          frame.stop_requested = true;
        }
      } catch (const core::Error& e) {
        // The view must not stop the robot's teleoperation: it is switched off and reported.
        view_error = e.what();
        LOG(ERROR) << "operator view: " << view_error << "; no view for the rest of the run";
      }
    }
    if (observer) observer(frame);
  };

  std::unique_ptr<LiveLoopSource> live_source;
  core::SensorSource* source = nullptr;
  if (input.live) {
    live_source = std::make_unique<LiveLoopSource>(input.live.get(), stop);
    source = live_source.get();
  } else if (input.paced) {
    source = input.paced.get();
  } else {
    source = &*input.stream;
  }
  if (options.on_live_ready && input.live) options.on_live_ready(input.udp_port);

  std::unique_ptr<backend::smoother::BackgroundSmoother> smoother;
  if (options.smoother) {
    backend::smoother::SmootherOptions smoother_options = config.smoother;
    // The flags may have switched sensors off since the config was read.
    smoother_options.noise.use_orientation = filter.sensors.use_orientation;
    smoother_options.noise.use_accelerometer = filter.sensors.use_accelerometer;
    smoother = std::make_unique<backend::smoother::BackgroundSmoother>(smoother_options, *camera,
                                                                       filter.q_IS);
  }

  RunFolder run;
  run.timing.stage_names = StageNames();
  run.pose_covariance.emplace();
  const TeleopOutcome result = RunTeleopLoop(loop, source, &estimator, &commander, link.get(),
                                             stop, frame_observer, &run, smoother.get());
  run.map = MapOf(estimator);
  if (smoother) {
    smoother->Finish();
    run.consistency = smoother->Reports();
    run.smoother_updates = smoother->Updates();
  }
  if (input.live) input.live->Stop();

  OperatorViewStats view_stats;
  if (view) {
    try {
      view->Close();
    } catch (const core::Error& e) {
      if (view_error.empty()) view_error = e.what();
      LOG(ERROR) << "operator view: " << e.what();
    }
    view_stats = view->stats();
    LOG(INFO) << "operator view: " << view_stats.frames << " frames shown, " << view_stats.dropped
              << " dropped (busy), " << view_stats.snapshots << " snapshots";
  }

  run.summary.text = {{"source", input.live ? "live" : "dataset"},
                      {"dataset", input.live ? "" : options.dataset_dir},
                      {"live_sources", input.live ? input.description : ""},
                      {"live_timestamps", input.live ? ToString(options.live_timestamps) : ""},
                      {"config", options.config_file},
                      {"orientation_source", input.orientation_source},
                      {"use_vision", filter.sensors.use_vision ? "true" : "false"},
                      {"use_orientation", filter.sensors.use_orientation ? "true" : "false"},
                      {"use_accelerometer", filter.sensors.use_accelerometer ? "true" : "false"},
                      {"use_gyroscope", filter.sensors.use_gyroscope ? "true" : "false"},
                      {"bootstrap", estimator.start_pose_from_pnp()
                                        ? "pnp on the known features (filter.bootstrap)"
                                        : "assumed initial pose (filter.initial_p_WI_m, initial_q_WI_wxyz)"},
                      {"realtime", options.realtime ? "true" : "false"},
                      {"robot", options.robot_address.empty() ? "none" : options.robot_address},
                      {"view", view_sink},
                      {"view_error", view_error},
                      {"ended", LoopEndName(result.ended)}};
  auto& n = run.summary.numbers;
  n = {{"frames", static_cast<double>(result.frames)},
       {"map_points", static_cast<double>(run.map.size())},
       {"unhealthy_frames", static_cast<double>(result.unhealthy_frames)},
       {"lost_frames", static_cast<double>(result.lost_frames)},
       {"rejected_updates", static_cast<double>(result.rejected_updates)},
       {"wall_s", result.wall_s},
       {"frame_ms_mean", result.frame_ms_mean},
       {"frame_ms_max", result.frame_ms_max},
       {"moves_sent", static_cast<double>(result.moves_sent)},
       {"heads_sent", static_cast<double>(result.heads_sent)},
       {"stops_sent", static_cast<double>(result.stops_sent)},
       {"decisions_suppressed", static_cast<double>(result.suppressed)}};
  // ---- The verified start (issue 22; docs/teleop.md, "summary.json"). ----
  n.emplace_back("waiting_frames", static_cast<double>(result.waiting_frames));
  n.emplace_back("bootstrap_withdrawals", static_cast<double>(result.bootstrap_withdrawals));
  n.emplace_back("bootstrap_frame", static_cast<double>(result.first_tracked_frame.value_or(-1)));
  n.emplace_back("bootstrap_verified_frame", static_cast<double>(result.first_verified_frame.value_or(-1)));
  run.summary.text.emplace_back("bootstrap_waiting_for", result.first_verified_frame ? "" : result.last_bootstrap_missing);
  for (auto& [key, value] : run.summary.text) {
    if (key == "bootstrap" && !result.first_tracked_frame) value = "none (the known features were never verified in view)";
  }
  // ---- End of the verified start. ----
  if (input.paced) n.emplace_back("realtime_max_lateness_ms", 1e-6 * input.paced->max_lateness_ns());
  if (smoother) AddSmootherStats(*smoother, result, &run);
  if (input.live) AddLiveStats(*input.live, &run);
  if (view) {
    n.emplace_back("view_frames", static_cast<double>(view_stats.frames));
    n.emplace_back("view_dropped", static_cast<double>(view_stats.dropped));
    n.emplace_back("view_snapshots", static_cast<double>(view_stats.snapshots));
    n.emplace_back("view_ms_mean", view_stats.frames > 0 ? view_stats.total_ms / view_stats.frames : 0.0);
    n.emplace_back("view_ms_max", view_stats.max_ms);
  }
  // Frame out of the source -> its commands handed to the link (the estimator's share).
  AddLatency("frame_to_queued", result.frame_to_queued, &n);
  if (!options.robot_address.empty()) {
    // Frame out of the source -> the command's last byte written to the robot's socket.
    AddLatency("frame_to_command", result.link.origin_latency, &n);
    n.emplace_back("robot_connections", static_cast<double>(result.link.connections));
    n.emplace_back("robot_connect_failures", static_cast<double>(result.link.connect_failures));
    n.emplace_back("robot_commands_written", static_cast<double>(result.link.commands_written));
    n.emplace_back("robot_commands_resent", static_cast<double>(result.link.commands_resent));
    n.emplace_back("robot_acks", static_cast<double>(result.link.acks));
    n.emplace_back("robot_nacks", static_cast<double>(result.link.nacks));
    n.emplace_back("robot_estimator_stops", static_cast<double>(result.link.estimator_stops));
    n.emplace_back("robot_shutdown_stop_acked", result.robot_acked_shutdown ? 1.0 : 0.0);
    n.emplace_back("end_drain_s", result.end_drain_s);
  }
  if (outcome) *outcome = result;
  return run;
}

std::string OutcomeLine(const TeleopOutcome& o, const RunFolder& run) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << o.frames << " frames in " << o.wall_s << " s ("
       << LoopEndName(o.ended) << "); frame " << o.frame_ms_mean << " ms mean, " << o.frame_ms_max
       << " ms max; " << run.map.size() << " map points; " << o.unhealthy_frames
       << " unhealthy, " << o.lost_frames << " lost frames; " << o.rejected_updates
       << " rejected updates; sent " << o.moves_sent << " move, " << o.heads_sent << " head, "
       << o.stops_sent << " stop (" << o.suppressed << " suppressed)";
  // The verified start (issue 22): a run that never started says so, and why.
  if (o.first_verified_frame) {
    line << "; start verified at frame " << *o.first_verified_frame << " (" << o.waiting_frames
         << " frames waited, " << o.bootstrap_withdrawals << " withdrawn)";
  } else {
    line << "; NOT STARTED: the known features were never verified in view, the robot was only "
         << "stopped (" << o.waiting_frames << " frames waited, " << o.bootstrap_withdrawals
         << " withdrawn; last: " << o.last_bootstrap_missing << ")";
  }
  const robot::LatencySummary& q = o.frame_to_queued;
  line << "; frame->queued " << q.mean_ms << " ms mean, " << q.p99_ms << " p99, " << q.max_ms
       << " max (" << q.count << ")";
  const robot::LatencySummary& w = o.link.origin_latency;
  if (o.link.connections > 0 || w.count > 0) {
    line << "; frame->command written " << w.mean_ms << " ms mean, " << w.p99_ms << " p99, "
         << w.max_ms << " max (" << w.count << "); robot connections " << o.link.connections
         << ", waited " << o.end_drain_s << " s for its last move, stop "
         << (o.robot_acked_shutdown ? "acked" : "NOT acked");
  }
  return line.str();
}

void CheckOutputFolder(const std::string& dir) {
  const fs::path target(dir);
  if (!fs::exists(target)) return;
  const bool is_run = fs::exists(target / "trajectory.tum");
  if (!fs::is_directory(target) || (!is_run && !fs::is_empty(target))) {
    core::ThrowFileError(dir, "exists and is not a run folder; not replaced");
  }
}

void WriteRunFolderAtomically(const std::string& dir, const RunFolder& run) {
  const fs::path target(dir);
  CheckOutputFolder(dir);
  fs::path temp = target;
  temp += ".partial";
  fs::remove_all(temp);
  WriteRunFolder(temp.string(), run);
  fs::remove_all(target);
  fs::rename(temp, target);
}

}  // namespace mimic::tools::teleop
