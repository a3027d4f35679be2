#include "tools/teleop/teleop_loop.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <iomanip>
#include <sstream>
#include <thread>

#include "robot/clock.h"

namespace mimic::tools::teleop {

namespace {

using Clock = std::chrono::steady_clock;

TrackStatus TrackStatusOf(const backend::FeatureReport& report) {
  switch (report.status) {
    case backend::FeatureTrackStatus::kMeasured: return TrackStatus::kMatched;
    case backend::FeatureTrackStatus::kFailed: return TrackStatus::kFailed;
    case backend::FeatureTrackStatus::kNotTried: return TrackStatus::kNotTried;
    case backend::FeatureTrackStatus::kRejected: return TrackStatus::kRejected;
    case backend::FeatureTrackStatus::kInitializing:
      // A ray is always searched when predicted; its match feeds the depth particles.
      if (report.matched()) return TrackStatus::kMatched;
      return report.predicted_uv_px.allFinite() ? TrackStatus::kFailed : TrackStatus::kNotTried;
  }
  return TrackStatus::kNotTried;
}

void AppendFrame(int frame, const backend::FrameResult& r, double total_ms, RunFolder* run) {
  core::StampedPose pose;
  pose.t_ns = r.t_ns;
  pose.p_RB = r.p_WI_m;
  pose.q_RB = r.q_WI;
  run->trajectory.push_back(pose);

  PoseCovariance covariance;
  covariance.t_ns = r.t_ns;
  covariance.P_p_W_m2 = r.P_p_W_m2;
  covariance.P_theta_W_rad2 = r.P_theta_W_rad2;
  if (!run->pose_covariance) run->pose_covariance.emplace();
  run->pose_covariance->push_back(covariance);
  if (r.time_offset) {
    if (!run->time_offset) run->time_offset.emplace();
    run->time_offset->push_back({r.t_ns, r.time_offset->t_d_s, r.time_offset->sigma_s});
  }

  FrameTiming timing;
  timing.frame = frame;
  timing.t_ns = r.t_ns;
  timing.features_in_map = r.features_in_map;
  timing.features_measured = r.features_measured;
  timing.stage_ms = {r.times.predict_ms, r.times.select_ms, r.times.measure_ms, r.times.update_ms,
                     r.times.map_ms};
  timing.total_ms = total_ms;
  run->timing.frames.push_back(timing);

  for (const backend::FeatureReport& f : r.features) {
    TrackObservation t;
    t.frame = frame;
    t.t_ns = r.t_ns;
    t.feature_id = f.id;
    const Eigen::Vector2d uv = f.matched() ? f.matched_uv_px : f.predicted_uv_px;
    t.u_px = uv.x();
    t.v_px = uv.y();
    t.status = TrackStatusOf(f);
    run->tracks.push_back(t);
  }
}

// Counts the decisions and keeps them in the run folder's record.
void Record(const std::vector<robot::CommandDecision>& decisions, TeleopOutcome* outcome,
            RunFolder* run) {
  for (const robot::CommandDecision& d : decisions) {
    run->commands.push_back(d);
    if (!d.sent) {
      ++outcome->suppressed;
      continue;
    }
    switch (d.command.kind) {
      case robot::CommandKind::kMove: ++outcome->moves_sent; break;
      case robot::CommandKind::kHead: ++outcome->heads_sent; break;
      case robot::CommandKind::kStop: ++outcome->stops_sent; break;
    }
  }
}

bool SentMoveOrHead(const std::vector<robot::CommandDecision>& decisions) {
  return std::any_of(decisions.begin(), decisions.end(), [](const robot::CommandDecision& d) {
    return d.sent && d.command.kind != robot::CommandKind::kStop;
  });
}

const char* HealthName(robot::EstimateHealth health) {
  switch (health) {
    case robot::EstimateHealth::kTracking: return "tracking";
    case robot::EstimateHealth::kTrackingLost: return "LOST";
    case robot::EstimateHealth::kFilterUnhealthy: return "UNHEALTHY";
    case robot::EstimateHealth::kDoubtful: return "DOUBTFUL";
    case robot::EstimateHealth::kInconsistent: return "INCONSISTENT";
    case robot::EstimateHealth::kWaitingForKnownFeatures: return "WAITING";
    case robot::EstimateHealth::kVerifyingBootstrap: return "VERIFYING";
  }
  return "?";
}

void LogProgress(const TeleopLoopOptions& options, int frames, const backend::FrameResult& r,
                 robot::EstimateHealth health, double total_ms, const robot::RobotLink& link) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(3) << "frame " << frames;
  if (options.expected_frames > 0) line << "/" << options.expected_frames;
  line << "  p_WI = (" << r.p_WI_m.x() << ", " << r.p_WI_m.y() << ", " << r.p_WI_m.z() << ") m  "
       << HealthName(health) << "  map " << r.features_in_map << " (+" << r.features_initializing
       << ")  measured " << r.features_measured << "  " << std::setprecision(2) << total_ms
       << " ms";
  if (!r.bootstrap_missing.empty()) line << " (" << r.bootstrap_missing << ")";
  const std::optional<robot::RobotState> state = link.LatestState();
  line << "  robot " << (link.connected() ? "connected" : "not connected");
  if (state) {
    line << std::setprecision(2) << " at (" << state->reported.x_m << ", " << state->reported.y_m
         << ") m";
  }
  LOG(INFO) << line.str();
}

// The robot's base has no target and stands still (robot-protocol.md: mode "idle").
constexpr char kIdleMode[] = "idle";

// Keeps the link alive until the robot reports, after `since_ns`, that it is idle; at most
// `max_s`, and not past a stop request. Returns the time spent [s].
double DrainRobot(robot::RobotLink* link, const TeleopLoopOptions& options,
                  const std::atomic<bool>* stop) {
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  // No robot that reports (none connected, or a recording link): nothing to wait for.
  if (!link->connected() || !link->LatestState()) return 0.0;
  const core::Timestamp_ns max_ns = core::SecondsToNanoseconds(options.end_drain_max_s);
  const auto poll = std::chrono::nanoseconds(core::SecondsToNanoseconds(options.end_drain_poll_s));
  while (link->connected() && robot::SteadyNow_ns() - start_ns < max_ns &&
         !(stop != nullptr && stop->load())) {
    link->KeepAlive();
    const std::optional<robot::RobotState> state = link->LatestState();
    if (state && state->received_ns > start_ns && state->reported.mode == kIdleMode &&
        !state->reported.moving) {
      break;
    }
    std::this_thread::sleep_for(poll);
  }
  return core::NanosecondsToSeconds(robot::SteadyNow_ns() - start_ns);
}

}  // namespace

const char* LoopEndName(LoopEnd end) {
  switch (end) {
    case LoopEnd::kEndOfData: return "end_of_data";
    case LoopEnd::kStopRequested: return "stop_requested";
  }
  return "unknown";
}

const std::vector<std::string>& StageNames() {
  static const std::vector<std::string> names = {"predict", "select", "measure", "update", "map"};
  return names;
}

robot::EstimateHealth HealthOf(const backend::FrameResult& result, int unmatched_frames_in_a_row,
                               const TeleopLoopOptions& options,
                               backend::smoother::ConsistencyLevel consistency) {
  if (!result.health.ok()) return robot::EstimateHealth::kFilterUnhealthy;
  if (!result.bootstrapped) return robot::EstimateHealth::kWaitingForKnownFeatures;
  if (options.lost_after_unmatched_frames > 0 &&
      unmatched_frames_in_a_row >= options.lost_after_unmatched_frames) {
    return robot::EstimateHealth::kTrackingLost;
  }
  if (consistency == backend::smoother::ConsistencyLevel::kInconsistent) {
    return robot::EstimateHealth::kInconsistent;
  }
  // A start on probation holds the robot (issue 22) before a doubt could slow it.
  if (result.bootstrap_stage == backend::BootstrapStage::kProbation) {
    return robot::EstimateHealth::kVerifyingBootstrap;
  }
  if (consistency == backend::smoother::ConsistencyLevel::kDoubtful) return robot::EstimateHealth::kDoubtful;
  return robot::EstimateHealth::kTracking;
}

namespace {

// One run of the loop: its parts, and the counters it fills.
class FrameLoop {
 public:
  FrameLoop(const TeleopLoopOptions& options, core::SensorSource* source,
            backend::Estimator* estimator, robot::RobotCommander* commander, robot::RobotLink* link,
            const std::atomic<bool>* stop, const FrameObserver& observer, RunFolder* run,
            SmootherTap* smoother, const SendPlanner& planner)
      : options_(options), source_(source), estimator_(estimator), commander_(commander),
        link_(link), stop_(stop), observer_(observer), run_(run), smoother_(smoother),
        planner_(planner),
        actuation_ns_(core::SecondsToNanoseconds(options.prediction.actuation_delay_s)) {}

  TeleopOutcome Run() {
    const Clock::time_point start = Clock::now();
    try {
      core::SensorSample sample;
      while (NextSample(&sample)) {
        if (OnSample(sample)) break;
      }
    } catch (...) {
      outcome_.ended = LoopEnd::kStopRequested;  // no waiting for the robot: stop it now
      Finish(start);
      throw;
    }
    Finish(start);
    return outcome_;
  }

 private:
  bool stop_set() const { return stop_ != nullptr && stop_->load(); }

  // False at the end of the source or on a stop request (outcome_.ended says which).
  bool NextSample(core::SensorSample* sample) {
    if (stop_set()) {
      outcome_.ended = LoopEnd::kStopRequested;
      return false;
    }
    if (!source_->Next(sample)) {
      outcome_.ended = stop_set() ? LoopEnd::kStopRequested : LoopEnd::kEndOfData;
      return false;
    }
    return true;
  }

  // One sample through the steps; true when the observer asked to stop after it.
  bool OnSample(const core::SensorSample& sample) {
    const core::Timestamp_ns arrival_ns = robot::SteadyNow_ns();
    const Clock::time_point sample_start = Clock::now();
    // 1. estimate
    const std::optional<backend::FrameResult> frame = estimator_->AddSample(sample);
    if (!frame) {
      if (smoother_ != nullptr) smoother_->OnSample(sample);  // 4. (an inertial sample)
      return false;
    }
    const double total_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - sample_start).count();
    const robot::EstimateHealth health = Judge(*frame);   // 2. judge
    Command(std::get<core::CameraFrame>(sample), *frame, health, arrival_ns);  // 3. command
    if (smoother_ != nullptr) smoother_->OnFrame(*frame, *estimator_);  // 4. smoother
    RecordFrame(*frame, health, total_ms);                // 5. record
    const bool stop = Show(std::get<core::CameraFrame>(sample), *frame, health, arrival_ns);  // 6.
    ++outcome_.frames;
    if (options_.progress_every_frames > 0 && outcome_.frames % options_.progress_every_frames == 0) {
      LogProgress(options_, outcome_.frames, *frame, health, total_ms, *link_);
    }
    if (stop) outcome_.ended = LoopEnd::kStopRequested;
    return stop;
  }

  robot::EstimateHealth Judge(const backend::FrameResult& frame) {
    unmatched_in_a_row_ = frame.features_measured > 0 ? 0 : unmatched_in_a_row_ + 1;
    return HealthOf(frame, unmatched_in_a_row_, options_,
                    smoother_ != nullptr ? smoother_->level()
                                         : backend::smoother::ConsistencyLevel::kConsistent);
  }

  void Command(const core::CameraFrame& image, const backend::FrameResult& frame,
               robot::EstimateHealth health, core::Timestamp_ns arrival_ns) {
    robot::PoseInput pose;
    pose.t_ns = frame.t_ns;
    pose.p_WI_m = frame.p_WI_m;
    pose.q_WI = frame.q_WI;
    pose.health = health;
    if (frame.bootstrapped && frame.health.ok()) PredictToSend(image, arrival_ns, &pose);
    commander_->OnPose(pose, arrival_ns);
    const core::Timestamp_ns queued_ns = robot::SteadyNow_ns();
    // The commands have left the estimator's hands: bookkeeping from here on.
    const std::vector<robot::CommandDecision>& decisions = commander_->last_decisions();
    if (SentMoveOrHead(decisions)) frame_to_queued_.Add(queued_ns - arrival_ns);
    Record(decisions, &outcome_, run_);
    last_t_ns_ = std::max(last_t_ns_, frame.t_ns);
  }

  // The pose at the send moment (docs/teleop.md, "Command at send time"); the frame's when
  // the plan has nothing to predict over (a replay as fast as possible without an actuation
  // delay: commands as the paper's) or the prediction fails.
  void PredictToSend(const core::CameraFrame& image, core::Timestamp_ns arrival_ns, robot::PoseInput* pose) {
    if (!options_.prediction.enabled || !planner_) return;
    if (!planner_(image, arrival_ns, actuation_ns_, &plan_)) return;
    if (plan_.horizon_ns == 0 && plan_.ahead.empty()) return;
    const std::optional<backend::PredictedPose> predicted =
        estimator_->PredictPose(plan_.ahead, pose->t_ns + plan_.horizon_ns);
    if (!predicted) {
      ++outcome_.prediction_failures;
      return;
    }
    pose->p_WI_m = predicted->p_WI_m;
    pose->q_WI = predicted->q_WI;
    ++outcome_.predicted_frames;
    outcome_.prediction_ahead_samples += predicted->samples_applied;
    horizon_.Add(plan_.horizon_ns);
  }

  void RecordFrame(const backend::FrameResult& frame, robot::EstimateHealth health, double total_ms) {
    AppendFrame(outcome_.frames, frame, total_ms, run_);
    frame_ms_sum_ += total_ms;
    outcome_.frame_ms_max = std::max(outcome_.frame_ms_max, total_ms);
    if (!frame.health.ok()) ++outcome_.unhealthy_frames;
    if (health == robot::EstimateHealth::kTrackingLost) ++outcome_.lost_frames;
    // The verified start (issue 22): frames waited for the known features, withdrawals.
    if (health == robot::EstimateHealth::kWaitingForKnownFeatures) ++outcome_.waiting_frames;
    if (frame.bootstrap_withdrawn) ++outcome_.bootstrap_withdrawals;
    if (frame.bootstrapped && !outcome_.first_tracked_frame) outcome_.first_tracked_frame = outcome_.frames;
    if (frame.bootstrap_stage == backend::BootstrapStage::kVerified && !outcome_.first_verified_frame) {
      outcome_.first_verified_frame = outcome_.frames;
    }
    if (!frame.bootstrap_missing.empty()) outcome_.last_bootstrap_missing = frame.bootstrap_missing;
    if (health == robot::EstimateHealth::kDoubtful) ++outcome_.doubtful_frames;
    if (health == robot::EstimateHealth::kInconsistent) {
      ++outcome_.inconsistent_frames;
      if (!outcome_.first_inconsistent_frame_t_ns) outcome_.first_inconsistent_frame_t_ns = frame.t_ns;
    }
  }

  // True when the observer asked to stop after this frame.
  bool Show(const core::CameraFrame& image, const backend::FrameResult& frame,
            robot::EstimateHealth health, core::Timestamp_ns arrival_ns) {
    if (!observer_) return false;
    FrameView view;
    view.frame_index = outcome_.frames;
    view.frame = &image;
    view.result = &frame;
    view.estimator = estimator_;
    view.health = health;
    view.decisions = &commander_->last_decisions();
    view.robot_state = link_->LatestState();
    view.arrival_ns = arrival_ns;
    observer_(view);
    return view.stop_requested;
  }

  void Finish(Clock::time_point start) {
    if (outcome_.ended == LoopEnd::kEndOfData && options_.end_drain_max_s > 0.0) {
      outcome_.end_drain_s = DrainRobot(link_, options_, stop_);
    }
    outcome_.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    outcome_.rejected_updates = estimator_->rejected_updates();
    outcome_.frame_ms_mean = outcome_.frames > 0 ? frame_ms_sum_ / outcome_.frames : 0.0;
    outcome_.frame_to_queued = frame_to_queued_.Summary();
    outcome_.prediction_horizon = horizon_.Summary();
    // The robot stops whatever ended the loop.
    outcome_.robot_acked_shutdown = commander_->Shutdown(last_t_ns_);
    Record(commander_->last_decisions(), &outcome_, run_);
    outcome_.link = link_->Stats();
  }

  const TeleopLoopOptions& options_;
  core::SensorSource* source_;
  backend::Estimator* estimator_;
  robot::RobotCommander* commander_;
  robot::RobotLink* link_;
  const std::atomic<bool>* stop_;
  const FrameObserver& observer_;
  RunFolder* run_;
  SmootherTap* smoother_;
  const SendPlanner& planner_;
  const core::Timestamp_ns actuation_ns_;

  TeleopOutcome outcome_;
  SendPlan plan_;  // reused: no allocation per frame once its vector has grown
  robot::LatencyRecorder horizon_;
  robot::LatencyRecorder frame_to_queued_;
  double frame_ms_sum_ = 0.0;
  int unmatched_in_a_row_ = 0;
  core::Timestamp_ns last_t_ns_ = 0;
};

}  // namespace

TeleopOutcome RunTeleopLoop(const TeleopLoopOptions& options, core::SensorSource* source,
                            backend::Estimator* estimator, robot::RobotCommander* commander,
                            robot::RobotLink* link, const std::atomic<bool>* stop,
                            const FrameObserver& observer, RunFolder* run, SmootherTap* smoother,
                            const SendPlanner& planner) {
  CHECK(source != nullptr && estimator != nullptr && commander != nullptr && link != nullptr &&
        run != nullptr);
  if (run->timing.stage_names.empty()) run->timing.stage_names = StageNames();
  return FrameLoop(options, source, estimator, commander, link, stop, observer, run, smoother, planner).Run();
}

}  // namespace mimic::tools::teleop
