#include "tools/teleop/run_summary.h"

#include <glog/logging.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/time.h"

namespace mimic::tools::teleop {

namespace {

using Numbers = std::vector<std::pair<std::string, double>>;

void AddLatency(const std::string& prefix, const robot::LatencySummary& s, Numbers* numbers) {
  numbers->emplace_back(prefix + "_count", static_cast<double>(s.count));
  numbers->emplace_back(prefix + "_mean_ms", s.mean_ms);
  numbers->emplace_back(prefix + "_p99_ms", s.p99_ms);
  numbers->emplace_back(prefix + "_max_ms", s.max_ms);
}

void AddText(const TeleopConfig& config, const TeleopOutcome& outcome, const SummaryInputs& in,
             RunFolder* run) {
  const TeleopOptions& flags = config.flags;
  const backend::SensorSwitches& sensors = config.app.filter.sensors;
  const bool live = flags.live();
  const auto yes_no = [](bool b) { return std::string(b ? "true" : "false"); };
  run->summary.text = {
      {"source", live ? "live" : "dataset"},
      {"dataset", live ? "" : flags.dataset_dir},
      {"live_sources", live ? in.live_description : ""},
      {"live_timestamps", live ? ToString(flags.live_timestamps) : ""},
      {"config", flags.config_file},
      {"orientation_source", in.orientation_source},
      {"use_vision", yes_no(sensors.use_vision)},
      {"use_orientation", yes_no(sensors.use_orientation)},
      {"use_accelerometer", yes_no(sensors.use_accelerometer)},
      {"use_gyroscope", yes_no(sensors.use_gyroscope)},
      {"bootstrap", in.start_pose_from_pnp
                        ? "pnp on the known features (filter.bootstrap)"
                        : "assumed initial pose (filter.initial_p_WI_m, initial_q_WI_wxyz)"},
      {"realtime", yes_no(flags.realtime)},
      {"robot", flags.robot_address.empty() ? "none" : flags.robot_address},
      {"view", in.view_sink},
      {"view_error", in.view_error},
      {"ended", LoopEndName(outcome.ended)}};
}

void AddFrameNumbers(const TeleopOutcome& o, const RunFolder& run, Numbers* n) {
  *n = {{"frames", static_cast<double>(o.frames)},
        {"map_points", static_cast<double>(run.map.size())},
        {"unhealthy_frames", static_cast<double>(o.unhealthy_frames)},
        {"lost_frames", static_cast<double>(o.lost_frames)},
        {"rejected_updates", static_cast<double>(o.rejected_updates)},
        {"wall_s", o.wall_s},
        {"frame_ms_mean", o.frame_ms_mean},
        {"frame_ms_max", o.frame_ms_max},
        {"moves_sent", static_cast<double>(o.moves_sent)},
        {"heads_sent", static_cast<double>(o.heads_sent)},
        {"stops_sent", static_cast<double>(o.stops_sent)},
        {"decisions_suppressed", static_cast<double>(o.suppressed)}};
  // The camera-inertial time offset at the end (filter.time_offset.estimate).
  if (run.time_offset && !run.time_offset->empty()) {
    n->emplace_back("time_offset_s", run.time_offset->back().t_d_s);
    n->emplace_back("time_offset_sigma_s", run.time_offset->back().sigma_s);
  }
}

// The verified start (issue 22; docs/teleop.md, "summary.json").
void AddBootstrapSummary(const TeleopOutcome& o, RunFolder* run) {
  Numbers& n = run->summary.numbers;
  n.emplace_back("waiting_frames", static_cast<double>(o.waiting_frames));
  n.emplace_back("bootstrap_withdrawals", static_cast<double>(o.bootstrap_withdrawals));
  n.emplace_back("bootstrap_frame", static_cast<double>(o.first_tracked_frame.value_or(-1)));
  n.emplace_back("bootstrap_verified_frame", static_cast<double>(o.first_verified_frame.value_or(-1)));
  run->summary.text.emplace_back("bootstrap_waiting_for",
                                 o.first_verified_frame ? "" : o.last_bootstrap_missing);
  for (auto& [key, value] : run->summary.text) {
    if (key == "bootstrap" && !o.first_verified_frame) {
      value = "none (the known features were never verified in view)";
    }
  }
}

void AddSmootherNumbers(const SummaryInputs& in, const TeleopOutcome& outcome, RunFolder* run) {
  const backend::smoother::BackgroundSmootherStats& stats = *in.smoother;
  Numbers& n = run->summary.numbers;
  double solve_ms_sum = 0.0, solve_ms_max = 0.0;
  for (const auto& u : *run->smoother_updates) {
    solve_ms_sum += u.solve.solve_ms;
    solve_ms_max = std::max(solve_ms_max, u.solve.solve_ms);
  }
  const int updates = static_cast<int>(run->smoother_updates->size());
  n.emplace_back("smoother_keyframes", static_cast<double>(stats.keyframes));
  n.emplace_back("smoother_deferred_frames", static_cast<double>(in.smoother_feed.deferred_frames));
  n.emplace_back("smoother_dropped_keyframes", static_cast<double>(in.smoother_feed.dropped_keyframes));
  n.emplace_back("smoother_rejected_keyframes", static_cast<double>(stats.rejected_keyframes));
  n.emplace_back("smoother_restarts", static_cast<double>(in.smoother_feed.restarts));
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
  // A run stopped before its first frame has no time origin: no time to report.
  const core::Timestamp_ns t0_ns = run->trajectory.empty() ? 0 : run->trajectory.front().t_ns;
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

void AddLiveNumbers(const std::vector<LiveSourceStats>& live, Numbers* n) {
  for (const LiveSourceStats& s : live) {
    const std::string prefix = s.name.rfind("camera", 0) == 0 ? "live_camera" : "live_imu";
    n->emplace_back(prefix + "_received", static_cast<double>(s.received));
    n->emplace_back(prefix + "_delivered", static_cast<double>(s.delivered));
    n->emplace_back(prefix + "_dropped_full", static_cast<double>(s.dropped_full));
    n->emplace_back(prefix + "_late", static_cast<double>(s.late));
    n->emplace_back(prefix + "_off_clock", static_cast<double>(s.off_clock));
    n->emplace_back(prefix + "_malformed", static_cast<double>(s.malformed));
    LOG(INFO) << s.name << ": received " << s.received << ", delivered " << s.delivered << ", dropped "
              << s.dropped_full << " (queue full), " << s.late << " late, " << s.off_clock << " off the stream's clock, "
              << s.malformed << " malformed";
    LOG_IF(ERROR, Starved(s)) << s.name << ": starved (more samples dropped as late or off its clock than "
                              << "delivered); the run is not healthy";
  }
}

void AddViewNumbers(const OperatorViewStats& v, Numbers* n) {
  n->emplace_back("view_frames", static_cast<double>(v.frames));
  n->emplace_back("view_dropped", static_cast<double>(v.dropped));
  n->emplace_back("view_snapshots", static_cast<double>(v.snapshots));
  n->emplace_back("view_ms_mean", v.frames > 0 ? v.total_ms / v.frames : 0.0);
  n->emplace_back("view_ms_max", v.max_ms);
}

void AddRobotNumbers(const TeleopOutcome& o, Numbers* n) {
  // Frame out of the source -> the command's last byte written to the robot's socket.
  AddLatency("frame_to_command", o.link.origin_latency, n);
  n->emplace_back("robot_connections", static_cast<double>(o.link.connections));
  n->emplace_back("robot_connect_failures", static_cast<double>(o.link.connect_failures));
  n->emplace_back("robot_commands_written", static_cast<double>(o.link.commands_written));
  n->emplace_back("robot_commands_resent", static_cast<double>(o.link.commands_resent));
  n->emplace_back("robot_acks", static_cast<double>(o.link.acks));
  n->emplace_back("robot_nacks", static_cast<double>(o.link.nacks));
  n->emplace_back("robot_estimator_stops", static_cast<double>(o.link.estimator_stops));
  n->emplace_back("robot_shutdown_stop_acked", o.robot_acked_shutdown ? 1.0 : 0.0);
  n->emplace_back("end_drain_s", o.end_drain_s);
}

// The command prediction (docs/teleop.md, "Command at send time").
void AddPredictionNumbers(const TeleopConfig& config, const TeleopOutcome& o, Numbers* n) {
  n->emplace_back("prediction_enabled", config.loop.prediction.enabled ? 1.0 : 0.0);
  n->emplace_back("actuation_delay_s", config.loop.prediction.actuation_delay_s);
  n->emplace_back("predicted_frames", static_cast<double>(o.predicted_frames));
  n->emplace_back("prediction_failures", static_cast<double>(o.prediction_failures));
  AddLatency("prediction_horizon", o.prediction_horizon, n);
  n->emplace_back("prediction_ahead_samples_mean",
                  o.predicted_frames > 0 ? static_cast<double>(o.prediction_ahead_samples) / o.predicted_frames : 0.0);
}

// --record and --replay_timing (docs/teleop.md, "Recording a session", "Exact replay").
void AddRecordingSummary(const TeleopConfig& config, const SummaryInputs& in, RunFolder* run) {
  const TeleopOptions& flags = config.flags;
  run->summary.text.emplace_back("replay_timing", flags.replay_timing == ReplayTiming::kRecorded ? "recorded" : "stream");
  if (flags.replay_timing == ReplayTiming::kRecorded) {
    run->summary.numbers.emplace_back("recorded_sequence_gaps", static_cast<double>(in.recorded_sequence_gaps));
  }
  if (flags.record_dir.empty()) return;
  run->summary.text.emplace_back("record", flags.record_dir);
  run->summary.text.emplace_back("record_error", in.recorder_error);
  const RecorderStats stats = in.recorder.value_or(RecorderStats{});
  Numbers& n = run->summary.numbers;
  n.emplace_back("record_samples", static_cast<double>(stats.samples));
  n.emplace_back("record_frames", static_cast<double>(stats.frames));
  n.emplace_back("record_dropped_full", static_cast<double>(stats.dropped_full));
  n.emplace_back("record_send_plans_dropped_full", static_cast<double>(stats.sends_dropped_full));
  n.emplace_back("record_queue_max", static_cast<double>(stats.max_queued));
}

}  // namespace

void BuildRunSummary(const TeleopConfig& config, const TeleopOutcome& outcome,
                     const SummaryInputs& inputs, RunFolder* run) {
  AddText(config, outcome, inputs, run);
  Numbers& n = run->summary.numbers;
  AddFrameNumbers(outcome, *run, &n);
  AddBootstrapSummary(outcome, run);
  if (inputs.realtime_max_lateness_ms) n.emplace_back("realtime_max_lateness_ms", *inputs.realtime_max_lateness_ms);
  if (inputs.realtime_steady_minus_sensor_ns) {
    n.emplace_back("realtime_steady_minus_sensor_ns", *inputs.realtime_steady_minus_sensor_ns);
  }
  if (inputs.smoother) AddSmootherNumbers(inputs, outcome, run);
  AddLiveNumbers(inputs.live, &n);
  if (inputs.view) AddViewNumbers(*inputs.view, &n);
  // Frame out of the source -> its commands handed to the link (the estimator's share).
  AddLatency("frame_to_queued", outcome.frame_to_queued, &n);
  AddPredictionNumbers(config, outcome, &n);
  AddRecordingSummary(config, inputs, run);
  if (config.link) AddRobotNumbers(outcome, &n);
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

}  // namespace mimic::tools::teleop
