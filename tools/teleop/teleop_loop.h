#pragma once
// The teleoperation loop (docs/teleop.md, "The pipeline"): per sample of any core::SensorSource
// (a replayed dataset, paced or not, or a live source)
//   1. estimate  backend::Estimator takes the sample (a camera frame gives a FrameResult)
//   2. judge     the frame's health: the filter's checks, lost tracking, the smoother's verdict
//   3. command   robot::RobotCommander: policy -> commands.csv record -> link (only queues)
//   4. smoother  the frame (and every other sample) to the smoother's feed, if there is one
//   5. record    the frame into the run folder (trajectory, covariance, timing, tracks)
//   6. show      an optional observer (the operator's view) sees the frame; a progress line
// It ends at the end of the source or when the stop flag is set (a signal), and always shuts
// the commander down, which stops the robot.
//
// Real-time path: steps 1-3 per camera frame; the smoother's feed, the bookkeeping, the
// observer and the link's locked calls (LatestState) come after the commands have been handed
// over, so they never add to the frame -> command latency.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "backend/estimator.h"
#include "backend/frame_result.h"
#include "backend/smoother/consistency_monitor.h"
#include "core/samples.h"
#include "core/sensor_stream.h"
#include "robot/command_policy.h"
#include "robot/latency_recorder.h"
#include "robot/robot_commander.h"
#include "robot/robot_link.h"
#include "tools/common/run_folder.h"
#include "tools/teleop/send_plan.h"
#include "tools/teleop/smoother_tap.h"
#include "tools/teleop/teleop_options.h"

namespace mimic::tools::teleop {

// What the loop shows an observer for each camera frame, after the commands left.
struct FrameView {
  int frame_index = 0;
  const core::CameraFrame* frame = nullptr;  // the image the estimator processed
  const backend::FrameResult* result = nullptr;
  const backend::Estimator* estimator = nullptr;  // the map: MapPoints(), state()
  robot::EstimateHealth health = robot::EstimateHealth::kTracking;
  const std::vector<robot::CommandDecision>* decisions = nullptr;  // this frame's
  std::optional<robot::RobotState> robot_state;  // the robot's last report (none: no robot yet)
  core::Timestamp_ns arrival_ns = 0;  // steady clock: when the frame came out of the source
  // Set by the observer to end the run after this frame as a stop request (the operator
  // view's window closed with q or Esc): the robot is stopped at once, no end drain.
  bool stop_requested = false;
};
using FrameObserver = std::function<void(FrameView&)>;

// How the loop ended.
enum class LoopEnd { kEndOfData, kStopRequested };
const char* LoopEndName(LoopEnd end);  // "end_of_data", "stop_requested"

struct TeleopOutcome {
  LoopEnd ended = LoopEnd::kEndOfData;
  int frames = 0;
  int unhealthy_frames = 0;  // the filter's health check failed
  int lost_frames = 0;       // tracking lost (no match for too long)
  int starved_streams = 0;   // live streams that starved (tools/teleop/live_source.h Starved)
  // The verified start (docs/filter.md, "A verified start"): frames without a state, waiting
  // for the known features; bootstraps withdrawn in their probation; the first frame tracked
  // (a bootstrap) and the first with the bootstrap verified (none: never); the last reason
  // the start waited for.
  int waiting_frames = 0;
  int bootstrap_withdrawals = 0;
  std::optional<int> first_tracked_frame;
  std::optional<int> first_verified_frame;
  std::string last_bootstrap_missing;
  int doubtful_frames = 0;      // the consistency monitor doubted the estimate (slower moves)
  int inconsistent_frames = 0;  // ... found the filter inconsistent (robot stopped)
  // The first frame the robot's health was inconsistent at: when the verdict reached the
  // robot, which is later than the keyframe it judged (that keyframe had to settle first).
  std::optional<core::Timestamp_ns> first_inconsistent_frame_t_ns;
  int rejected_updates = 0;
  double wall_s = 0.0;
  double frame_ms_mean = 0.0;  // estimator time per camera frame
  double frame_ms_max = 0.0;
  // Camera frame out of the source -> its move/head commands handed to the link (OnPose
  // returned), over the frames that sent one.
  robot::LatencySummary frame_to_queued;
  // The command prediction (docs/teleop.md, "Command at send time"): frames commanded with a
  // predicted pose, the horizon (frame stamp -> the moment predicted to), the samples received
  // after the frame that the predictions applied, and predictions that failed (the frame's
  // pose was used).
  std::int64_t predicted_frames = 0;
  robot::LatencySummary prediction_horizon;
  std::int64_t prediction_ahead_samples = 0;
  std::int64_t prediction_failures = 0;
  // Sent decisions by kind, and suppressed ones.
  std::int64_t moves_sent = 0;
  std::int64_t heads_sent = 0;
  std::int64_t stops_sent = 0;  // the shutdown stop included
  std::int64_t suppressed = 0;
  bool robot_acked_shutdown = false;
  double end_drain_s = 0.0;  // time spent waiting for the robot's last move
  robot::LinkStats link;  // at the end (frame -> written-to-socket latency: link.origin_latency)
};

// Runs `source` through `estimator` until its end or `*stop` (may be null) becomes true; fills
// `run` (trajectory, covariances, timing, tracks, commands; not the map or the summary), then
// shuts `commander` down. `link` is the commander's (for its state and statistics). Exceptions
// from the source (a sample that cannot be produced) propagate, after the shutdown.
// With a `smoother` (mimic_teleop --smoother), every sample and frame result also goes to its
// feed, after the frame's commands have left; its latest consistency verdict joins the health
// the policy sees on the next frames (doubtful: slower, inconsistent: stop). The loop does not
// finish the smoother.
// With a `planner` and options.prediction.enabled, the pose the policy gets for a tracked,
// healthy frame is the estimator's prediction to the send moment (Estimator::PredictPose with
// the planner's horizon and samples); its stamp stays the frame's.
TeleopOutcome RunTeleopLoop(const TeleopLoopOptions& options, core::SensorSource* source,
                            backend::Estimator* estimator, robot::RobotCommander* commander,
                            robot::RobotLink* link, const std::atomic<bool>* stop,
                            const FrameObserver& observer, RunFolder* run,
                            SmootherTap* smoother = nullptr, const SendPlanner& planner = {});

// The estimator's verdict on a frame as the policy sees it. `unmatched_frames_in_a_row`
// includes this frame. The filter's own checks, no state (waiting for the known features) and
// lost tracking come first; then an inconsistent verdict of the consistency monitor, a
// bootstrap on probation (verifying), a doubtful verdict (consistent when there is no
// smoother).
robot::EstimateHealth HealthOf(const backend::FrameResult& result, int unmatched_frames_in_a_row,
                               const TeleopLoopOptions& options,
                               backend::smoother::ConsistencyLevel consistency =
                                   backend::smoother::ConsistencyLevel::kConsistent);

// The stages of timing.csv, in the order of backend::StageTimes.
const std::vector<std::string>& StageNames();

}  // namespace mimic::tools::teleop
