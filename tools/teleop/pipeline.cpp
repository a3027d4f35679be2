#include "tools/teleop/pipeline.h"

#include <glog/logging.h>

#include <utility>

#include "core/error.h"
#include "robot/recording_robot_link.h"
#include "robot/tcp_robot_link.h"
#include "tools/teleop/run_summary.h"

namespace mimic::tools::teleop {

namespace {
// The name this client gives in its hello (docs/robot-protocol.md).
constexpr char kClientName[] = "mimic_teleop";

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
}  // namespace

TeleopPipeline::TeleopPipeline(TeleopConfig config, const std::atomic<bool>* stop)
    : config_(std::move(config)), stop_(stop) {
  const AppConfig& app = config_.app;
  input_ = SensorInput::Open(config_, stop_);
  camera_ = core::MakeCamera(input_->camera());
  OpenRobot();
  estimator_ = std::make_unique<backend::Estimator>(app.filter, app.frontend, *camera_, app.filter.q_IS);
  if (!config_.flags.record_dir.empty()) OpenRecorder();
  const cv::Size image_size(input_->camera().width_px, input_->camera().height_px);
  if (config_.web) {
    web_ = std::make_unique<WebTap>(*config_.web, config_.view_drawing, image_size, app.robot,
                                    commander_.get(), link_.get(), "--web " + config_.flags.web_address);
  }
  // The view after everything that can fail on bad input: it creates files (the smoother's
  // tap below cannot fail).
  if (config_.view) {
    view_ = std::make_unique<ViewTap>(*config_.view, image_size, app.robot, config_.view_flag);
  }
  if (config_.flags.smoother) {
    smoother_ = std::make_unique<SmootherTap>(app.smoother, *camera_, app.filter.q_IS);
  }
}

TeleopPipeline::~TeleopPipeline() = default;

// The robot: over TCP, or a recording link that keeps what would have left.
void TeleopPipeline::OpenRobot() {
  const robot::CommandLimits limits = robot::PolicyCommandLimits(config_.app.robot);
  if (config_.link) {
    link_ = std::make_unique<robot::TcpRobotLink>(*config_.link, limits, kClientName);
    LOG(INFO) << "robot link to " << config_.link->address;
  } else {
    link_ = std::make_unique<robot::RecordingRobotLink>(limits);
  }
  commander_ = std::make_unique<robot::RobotCommander>(config_.app.robot, link_.get(), /*log=*/nullptr);
}

// The recording (--record): its staging folder is made now, renamed into place at the end.
void TeleopPipeline::OpenRecorder() {
  const TeleopOptions& flags = config_.flags;
  RecordingSetup setup;
  setup.camera = input_->camera();
  setup.inertial = input_->inertial_calibration();
  setup.orientation = input_->orientation_calibration();
  setup.config_file = flags.config_file;
  setup.run = {{"source", flags.live() ? "live" : "dataset"},
               {"input", input_->description()},
               {"config", flags.config_file},
               {"orientation_source", input_->orientation_source()},
               {"live_timestamps", flags.live() ? ToString(flags.live_timestamps) : ""},
               {"camera_latency_s", flags.camera_latency_s},
               {"imu_latency_s", flags.imu_latency_s},
               {"realtime", flags.realtime},
               {"replay_camera_delay_s", flags.replay_camera_delay_s},
               {"use_inertial", flags.use_inertial},
               {"use_vision", flags.use_vision},
               {"smoother", flags.smoother},
               {"replay", "mimic_teleop --dataset " + flags.record_dir + " --config " + flags.record_dir +
                              "/config.yaml --replay_timing recorded --out RUN" +
                              (flags.use_inertial ? "" : " --no-inertial") + (flags.use_vision ? "" : " --no-vision")}};
  recorder_ = std::make_unique<SessionRecorder>(flags.record_dir, "--record " + flags.record_dir, std::move(setup),
                                                config_.loop.record);
  recording_source_ = std::make_unique<RecordingSource>(input_->source(), recorder_.get());
}

RunFolder TeleopPipeline::Run(const FrameObserver& observer, TeleopOutcome* outcome) {
  TeleopLoopOptions loop = config_.loop;
  loop.expected_frames = input_->expected_frames();
  const FrameObserver frame_observer = [&](FrameView& frame) {
    if (view_) view_->OnFrame(&frame);
    if (web_) web_->OnFrame(frame);
    if (observer) observer(frame);
  };
  if (config_.flags.on_live_ready && input_->live()) config_.flags.on_live_ready(input_->udp_port());
  if (config_.flags.on_web_ready && web_) config_.flags.on_web_ready(web_->port(), web_->url());

  RunFolder run;
  run.timing.stage_names = StageNames();
  run.pose_covariance.emplace();
  // The command prediction's plan comes from the input; a recording keeps it for the replay.
  const SendPlanner planner = [this](const core::CameraFrame& frame, core::Timestamp_ns arrival_ns,
                                     core::Timestamp_ns actuation_ns, SendPlan* plan) {
    if (!input_->PlanSend(frame, arrival_ns, actuation_ns, plan)) return false;
    if (recorder_) {
      recorder_->OnSend({frame.t_ns, plan->horizon_ns, static_cast<int>(plan->ahead.size())});
    }
    return true;
  };
  core::SensorSource* source = recording_source_ ? recording_source_.get() : input_->source();
  TeleopOutcome result = RunTeleopLoop(loop, source, estimator_.get(), commander_.get(), link_.get(),
                                             stop_, frame_observer, &run, smoother_.get(), planner);
  for (const LiveSourceStats& stats : input_->LiveStats()) result.starved_streams += Starved(stats) ? 1 : 0;
  if (outcome) *outcome = result;
  return Finish(result, std::move(run));
}

// The parts wound down and their counts into the run folder.
RunFolder TeleopPipeline::Finish(const TeleopOutcome& outcome, RunFolder run) {
  run.map = MapOf(*estimator_);
  SummaryInputs summary;
  if (smoother_) {
    smoother_->Finish();
    run.consistency = smoother_->Reports();
    run.smoother_updates = smoother_->Updates();
    summary.smoother = smoother_->SmootherStats();
    summary.smoother_feed = smoother_->stats();
  }
  input_->Stop();
  if (web_) web_->Close();
  if (view_) {
    view_->Close();
    summary.view_sink = view_->sink();
    summary.view_error = view_->error();
    summary.view = view_->stats();
  }
  summary.orientation_source = input_->orientation_source();
  summary.live_description = input_->description();
  summary.start_pose_from_pnp = estimator_->start_pose_from_pnp();
  if (input_->paced()) {
    summary.realtime_max_lateness_ms = 1e-6 * input_->max_lateness_ns();
    summary.realtime_steady_minus_sensor_ns =
        static_cast<double>(input_->paced()->steady_minus_sensor_ns());
  }
  summary.live = input_->LiveStats();
  summary.recorded_sequence_gaps = input_->recorded_sequence_gaps();
  if (recorder_) {
    try {
      summary.recorder = recorder_->Finish();
    } catch (const core::Error& e) {
      // The run itself is not at fault: its folder is written, the recording is not.
      LOG(ERROR) << e.what();
      summary.recorder_error = e.what();
    }
  }
  BuildRunSummary(config_, outcome, summary, &run);
  return run;
}

RunFolder RunTeleop(const TeleopOptions& options, const std::atomic<bool>* stop,
                    const FrameObserver& observer, TeleopOutcome* outcome) {
  TeleopPipeline pipeline(ResolveTeleopConfig(options), stop);
  return pipeline.Run(observer, outcome);
}

}  // namespace mimic::tools::teleop
