#pragma once
// The command policy (paper Sec. IV.C): from the stream of estimated interface poses to move,
// head and stop commands, each decision sent or suppressed with its reason (docs/robot.md
// defines every rule and reason; commands.csv records every decision).
//
// A deterministic state machine: its decisions depend only on the sequence of poses (and
// their timestamps) it has been given, never on the wall clock or the link, so a recorded
// run replays to the same commands and the rules can be tested frame by frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/time.h"
#include "robot/policy_options.h"
#include "robot/robot_command.h"

namespace mimic::robot {

// What the estimator says about the pose it hands over.
enum class EstimateHealth {
  kTracking,         // a usable estimate
  kTrackingLost,     // vision lost the map (too few features matched)
  kFilterUnhealthy,  // the filter's own checks failed (covariance, innovations)
  // The consistency monitor's verdicts (the sliding-window smoother checks the filter against
  // its own re-estimate):
  kDoubtful,      // the estimate may be off: moves are still sent, slower (doubtful_speed_scale)
  kInconsistent,  // the filter is inconsistent: the robot is stopped, as for kFilterUnhealthy
  // The start (docs/filter.md, "A verified start"):
  kWaitingForKnownFeatures,  // no estimate yet: the known features are not in view as required
                             // (or a bootstrap was withdrawn); the robot is stopped
  kVerifyingBootstrap,       // tracking, but the bootstrap's probation has not passed yet: no
                             // move or head command (bootstrap_hold), no stop either
};

std::string EstimateHealthName(EstimateHealth health);  // "tracking", "doubtful", ...
bool ParseEstimateHealth(const std::string& name, EstimateHealth* health);

struct PoseInput {
  core::Timestamp_ns t_ns = 0;  // the camera frame's timestamp
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();
  EstimateHealth health = EstimateHealth::kTracking;
  // The operator's emergency stop is engaged (mimic_teleop --web; RobotCommander's
  // EngageOperatorStop): a fault like the estimator's, which overrides every verdict.
  bool operator_stop = false;
};

enum class DecisionReason {
  // Why a command was sent.
  kMovedLongitudinal,  // move: at least min_longitudinal_move_m along x^WE since the last target
  kMovedLateral,       // move: at least min_lateral_move_m along y^WE since the last target
  kResumeAfterStop,    // move: the first target after a stop (the robot halted short of the last)
  kSlowDown,           // move: the speed fell (a doubt began) below the last move's, which the
                       // robot may still be driving at: the current target again, slower
  kHeadPeriod,         // head: head_period_s since the last head command, target inside the range
  kHeadClamped,        // head: as kHeadPeriod, target clamped into the head's movable range
  // Why a stop was sent, or (suppressed) why no move or head command was.
  kTrackingLost,
  kFilterUnhealthy,
  kInconsistent,      // the consistency monitor found the filter inconsistent
  kNonFinitePose,     // the pose holds a NaN or infinity, or a zero quaternion
  kOutsideWorkspace,  // the move target lies beyond max_target_abs_m
  kShutdown,          // the policy was shut down (a stop, then nothing)
  kWaitingForKnownFeatures,  // no estimate yet (health waiting_for_known_features)
  kOperatorStop,             // the operator's emergency stop is engaged (under any health)
  // Why a move or head command was suppressed.
  kRateLimit,       // less than move_period_s (head_period_s) since the last one sent
  kBelowThreshold,  // move: not moved enough along either axis since the last target
  kTimeBackwards,   // the pose is older than one already decided on
  kLinkRejected,    // the policy sent it, the link refused it (policy and robot limits
                    // disagree: a configuration error, which the check reports)
  kBootstrapHold,   // the bootstrap is not verified yet (health verifying_bootstrap)
  kResumeHold,      // after an estimator fault, not yet tracking for resume_after_fault_s
};

std::string DecisionReasonName(DecisionReason reason);  // "moved_longitudinal", ...
bool ParseDecisionReason(const std::string& name, DecisionReason* reason);
// True for the reasons that stop the robot: tracking lost, filter unhealthy, inconsistent,
// waiting for the known features, the operator's stop, non-finite pose, outside the workspace,
// shutdown.
bool IsStopReason(DecisionReason reason);

// The stop reason the estimator's verdict calls for: tracking_lost, filter_unhealthy,
// inconsistent or waiting_for_known_features; none for a usable (tracking, doubtful) estimate
// or one on probation (verifying_bootstrap, which holds moves and heads without a stop). The policy and the check of
// commands.csv both judge the verdict by it.
std::optional<DecisionReason> HealthFault(EstimateHealth health);
// True when a decision under `fault` and `health` starts the wait for resume_after_fault_s of
// tracking: a fault of the estimate (tracking lost, filter unhealthy, inconsistent, non-finite
// pose, outside the workspace), also while the operator's stop covers it; not the operator's
// stop alone (a person's decision, lifted by a person), not the wait for the known features
// (the bootstrap's probation follows it) and not the shutdown.
bool StartsResumeHold(DecisionReason fault, EstimateHealth health);
// Whether the resume hold still holds at `t_ns` for an estimate tracking since
// `tracking_since_ns` (none: not tracking now). Shared by the policy and the check.
bool ResumeHoldLasts(core::Timestamp_ns t_ns, const std::optional<core::Timestamp_ns>& tracking_since_ns,
                     core::Timestamp_ns resume_after_fault_ns);
// The speed every move carries under `health`: max_speed_mps, times doubtful_speed_scale while
// the estimate is doubtful (a wrong target then costs less distance before it is corrected).
double MoveSpeed_mps(EstimateHealth health, const PolicyOptions& options);

struct CommandDecision {
  core::Timestamp_ns t_ns = 0;  // of the pose that caused it
  // The command's kind, and its values when has_values (a stop has none; nor has a move or
  // head decision suppressed because the pose itself was unusable or not yet verified).
  RobotCommand command;
  bool has_values = false;
  bool sent = false;  // handed to the robot link (true) or suppressed (false)
  DecisionReason reason = DecisionReason::kRateLimit;
  // The estimator's verdict on the pose behind the decision (the shutdown stop, which no pose
  // caused: the last pose's). Recorded so a check of commands.csv can judge the move speed and
  // the health stops without the poses.
  EstimateHealth health = EstimateHealth::kTracking;
};

// The paper's mapping: (x^WE, y^WE) = (z^W, x^W). W's origin is the interface's start and WE's
// origin the robot's start, so the robot repeats the user's displacement, offset by where it
// started: 1.5 m to the user's right (docs/robot.md).
Eigen::Vector2d MoveTargetOf(const Eigen::Vector3d& p_WI_m);
// Where in W the robot stands (on the floor) when it is at (x^WE, y^WE): p_W_WE + (y, 0, x).
Eigen::Vector3d RobotPositionInW(const Eigen::Vector2d& p_WE_m, const PolicyOptions& options);

// Which threshold a displacement (in WE, since the last target sent) crosses. Both compare with
// ">=" (the paper: "larger than or equal to"), allowing kThresholdTolerance_m for rounding
// (0.3 - 0.1 is 0.19999999999999998).
enum class ThresholdCrossed { kNone, kLongitudinal, kLateral };
inline constexpr double kThresholdTolerance_m = 1e-9;
ThresholdCrossed MoveThresholdCrossed(const Eigen::Vector2d& displacement_WE_m,
                                      const PolicyOptions& options);

// Frame timestamps jitter (and 30 Hz does not divide a second into whole nanoseconds), so a
// rate limit accepts a decision this much early: 32 frames at 30 Hz are one move period even
// when they span 1 ns less than 32/30 s. "At most once per period" holds to within this.
inline constexpr core::Timestamp_ns kRateTolerance_ns = 1000000;  // 1 ms
// True when a command last sent at `last_sent_ns` may be sent again at `t_ns`.
bool RatePermits(core::Timestamp_ns t_ns, const std::optional<core::Timestamp_ns>& last_sent_ns,
                 core::Timestamp_ns period_ns);
// True when a move at speed_mps must be sent as kSlowDown: the last move sent went faster, so
// the robot may still be driving toward it at that speed.
bool SlowDownDue(const std::optional<double>& last_move_speed_mps, double speed_mps);

class CommandPolicy {
 public:
  // `options` as validated by LoadPolicyOptions.
  explicit CommandPolicy(const PolicyOptions& options);

  // The decisions for one pose, appended to *decisions, in this order: a stop (only when the
  // pose starts a fault), then one move decision, then one head decision.
  void Decide(const PoseInput& pose, std::vector<CommandDecision>* decisions);
  std::vector<CommandDecision> Decide(const PoseInput& pose);

  // A stop (reason shutdown); every later decision is suppressed with reason shutdown.
  CommandDecision Shutdown(core::Timestamp_ns t_ns);

  const PolicyOptions& options() const { return options_; }

 private:
  // Decide without the health column (Decide fills it in).
  void DecideRules(const PoseInput& pose, std::vector<CommandDecision>* decisions);
  // The fault that makes `pose` unusable, if any.
  std::optional<DecisionReason> FaultOf(const PoseInput& pose, const Eigen::Vector2d& target) const;
  CommandDecision DecideMove(core::Timestamp_ns t_ns, const Eigen::Vector2d& target_WE_m,
                             EstimateHealth health);
  CommandDecision DecideHead(core::Timestamp_ns t_ns, const Eigen::Quaterniond& q_WI);

  PolicyOptions options_;
  core::Timestamp_ns move_period_ns_;
  core::Timestamp_ns head_period_ns_;

  std::optional<core::Timestamp_ns> last_t_ns_;
  std::optional<core::Timestamp_ns> last_move_sent_ns_;
  std::optional<core::Timestamp_ns> last_head_sent_ns_;
  // The robot starts at WE's origin, which is where the user's start maps to: that is the
  // "last target" until the first move is sent.
  Eigen::Vector2d last_target_WE_m_ = Eigen::Vector2d::Zero();
  EstimateHealth last_health_ = EstimateHealth::kTracking;  // of the last pose decided on
  bool in_fault_ = false;        // a stop has been sent and no usable pose has arrived since
  bool resume_pending_ = false;  // a stop has been sent and no move since
  // Held after an estimator fault (ResumeHoldsFor) until tracking for resume_after_fault_s;
  // tracking_since_ns_: since when the estimate has been tracking without a break.
  bool resume_hold_ = false;
  std::optional<core::Timestamp_ns> tracking_since_ns_;
  core::Timestamp_ns resume_after_fault_ns_;
  std::optional<double> last_move_speed_mps_;  // of the last move sent
  bool shut_down_ = false;
};

}  // namespace mimic::robot
