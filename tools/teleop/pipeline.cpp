#include "tools/teleop/pipeline.h"

#include <glog/logging.h>

#include <utility>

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
  // The view after everything that can fail on bad input: it creates files (the smoother's
  // tap below cannot fail).
  if (config_.view) {
    const cv::Size image_size(input_->camera().width_px, input_->camera().height_px);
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

RunFolder TeleopPipeline::Run(const FrameObserver& observer, TeleopOutcome* outcome) {
  TeleopLoopOptions loop = config_.loop;
  loop.expected_frames = input_->expected_frames();
  const FrameObserver frame_observer = [&](FrameView& frame) {
    if (view_) view_->OnFrame(&frame);
    if (observer) observer(frame);
  };
  if (config_.flags.on_live_ready && input_->live()) config_.flags.on_live_ready(input_->udp_port());

  RunFolder run;
  run.timing.stage_names = StageNames();
  run.pose_covariance.emplace();
  TeleopOutcome result = RunTeleopLoop(loop, input_->source(), estimator_.get(), commander_.get(),
                                       link_.get(), stop_, frame_observer, &run, smoother_.get());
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
  if (view_) {
    view_->Close();
    summary.view_sink = view_->sink();
    summary.view_error = view_->error();
    summary.view = view_->stats();
  }
  summary.orientation_source = input_->orientation_source();
  summary.live_description = input_->description();
  summary.start_pose_from_pnp = estimator_->start_pose_from_pnp();
  if (input_->paced()) summary.realtime_max_lateness_ms = 1e-6 * input_->max_lateness_ns();
  summary.live = input_->LiveStats();
  BuildRunSummary(config_, outcome, summary, &run);
  return run;
}

RunFolder RunTeleop(const TeleopOptions& options, const std::atomic<bool>* stop,
                    const FrameObserver& observer, TeleopOutcome* outcome) {
  TeleopPipeline pipeline(ResolveTeleopConfig(options), stop);
  return pipeline.Run(observer, outcome);
}

}  // namespace mimic::tools::teleop
