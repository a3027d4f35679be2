#include "robot/command_policy.h"

#include <algorithm>
#include <cmath>

#include "core/rotation.h"

namespace mimic::robot {

namespace {

// Below this norm a quaternion holds no rotation (it cannot be normalized reliably).
constexpr double kMinQuaternionNorm = 1e-6;

// A name table over an enum: commands.csv spells reasons and health this way.
template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

template <typename Enum, std::size_t N>
std::string NameIn(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& e : table) {
    if (e.value == value) return e.name;
  }
  return "unknown";
}

template <typename Enum, std::size_t N>
bool ParseIn(const EnumName<Enum> (&table)[N], const std::string& name, Enum* value) {
  for (const EnumName<Enum>& e : table) {
    if (name == e.name) {
      *value = e.value;
      return true;
    }
  }
  return false;
}

constexpr EnumName<DecisionReason> kReasonNames[] = {
    {DecisionReason::kMovedLongitudinal, "moved_longitudinal"},
    {DecisionReason::kMovedLateral, "moved_lateral"},
    {DecisionReason::kResumeAfterStop, "resume_after_stop"},
    {DecisionReason::kSlowDown, "slow_down"},
    {DecisionReason::kHeadPeriod, "head_period"},
    {DecisionReason::kHeadClamped, "head_clamped"},
    {DecisionReason::kTrackingLost, "tracking_lost"},
    {DecisionReason::kFilterUnhealthy, "filter_unhealthy"},
    {DecisionReason::kInconsistent, "inconsistent"},
    {DecisionReason::kNonFinitePose, "non_finite_pose"},
    {DecisionReason::kOutsideWorkspace, "outside_workspace"},
    {DecisionReason::kShutdown, "shutdown"},
    {DecisionReason::kRateLimit, "rate_limit"},
    {DecisionReason::kBelowThreshold, "below_threshold"},
    {DecisionReason::kTimeBackwards, "time_backwards"},
    {DecisionReason::kLinkRejected, "link_rejected"},
    {DecisionReason::kWaitingForKnownFeatures, "waiting_for_known_features"},
    {DecisionReason::kBootstrapHold, "bootstrap_hold"},
    {DecisionReason::kResumeHold, "resume_hold"},
    {DecisionReason::kOperatorStop, "operator_stop"},
};

constexpr EnumName<EstimateHealth> kHealthNames[] = {
    {EstimateHealth::kTracking, "tracking"},
    {EstimateHealth::kTrackingLost, "tracking_lost"},
    {EstimateHealth::kFilterUnhealthy, "filter_unhealthy"},
    {EstimateHealth::kDoubtful, "doubtful"},
    {EstimateHealth::kInconsistent, "inconsistent"},
    {EstimateHealth::kWaitingForKnownFeatures, "waiting_for_known_features"},
    {EstimateHealth::kVerifyingBootstrap, "verifying_bootstrap"},
};

bool PoseIsFinite(const PoseInput& pose) {
  return pose.p_WI_m.allFinite() && pose.q_WI.coeffs().allFinite() &&
         pose.q_WI.norm() >= kMinQuaternionNorm;
}

CommandDecision Suppressed(core::Timestamp_ns t_ns, CommandKind kind, DecisionReason reason) {
  CommandDecision d;
  d.t_ns = t_ns;
  d.command.kind = kind;
  d.sent = false;
  d.reason = reason;
  return d;
}

CommandDecision StopDecision(core::Timestamp_ns t_ns, DecisionReason reason) {
  CommandDecision d;
  d.t_ns = t_ns;
  d.command = RobotCommand::Stop();
  d.sent = true;
  d.reason = reason;
  return d;
}

}  // namespace

std::string DecisionReasonName(DecisionReason reason) { return NameIn(kReasonNames, reason); }

bool ParseDecisionReason(const std::string& name, DecisionReason* reason) {
  return ParseIn(kReasonNames, name, reason);
}

std::string EstimateHealthName(EstimateHealth health) { return NameIn(kHealthNames, health); }

bool ParseEstimateHealth(const std::string& name, EstimateHealth* health) {
  return ParseIn(kHealthNames, name, health);
}

bool IsStopReason(DecisionReason reason) {
  switch (reason) {
    case DecisionReason::kTrackingLost:
    case DecisionReason::kFilterUnhealthy:
    case DecisionReason::kInconsistent:
    case DecisionReason::kWaitingForKnownFeatures:
    case DecisionReason::kOperatorStop:
    case DecisionReason::kNonFinitePose:
    case DecisionReason::kOutsideWorkspace:
    case DecisionReason::kShutdown: return true;
    default: return false;
  }
}

namespace {

bool IsEstimateFault(DecisionReason fault) {
  switch (fault) {
    case DecisionReason::kTrackingLost:
    case DecisionReason::kFilterUnhealthy:
    case DecisionReason::kInconsistent:
    case DecisionReason::kNonFinitePose:
    case DecisionReason::kOutsideWorkspace: return true;
    default: return false;
  }
}

}  // namespace

bool StartsResumeHold(DecisionReason fault, EstimateHealth health) {
  const std::optional<DecisionReason> verdict = HealthFault(health);
  return IsEstimateFault(fault) || (verdict && IsEstimateFault(*verdict));
}

bool ResumeHoldLasts(core::Timestamp_ns t_ns, const std::optional<core::Timestamp_ns>& tracking_since_ns,
                     core::Timestamp_ns resume_after_fault_ns) {
  return !tracking_since_ns || t_ns - *tracking_since_ns < resume_after_fault_ns;
}

std::optional<DecisionReason> HealthFault(EstimateHealth health) {
  // No default: a new verdict must be placed here, on one side or the other.
  switch (health) {
    case EstimateHealth::kTracking:
    case EstimateHealth::kDoubtful:
    case EstimateHealth::kVerifyingBootstrap: return std::nullopt;
    case EstimateHealth::kWaitingForKnownFeatures: return DecisionReason::kWaitingForKnownFeatures;
    case EstimateHealth::kTrackingLost: return DecisionReason::kTrackingLost;
    case EstimateHealth::kFilterUnhealthy: return DecisionReason::kFilterUnhealthy;
    case EstimateHealth::kInconsistent: return DecisionReason::kInconsistent;
  }
  return std::nullopt;
}

double MoveSpeed_mps(EstimateHealth health, const PolicyOptions& options) {
  return health == EstimateHealth::kDoubtful ? options.max_speed_mps * options.doubtful_speed_scale
                                             : options.max_speed_mps;
}

Eigen::Vector2d MoveTargetOf(const Eigen::Vector3d& p_WI_m) {
  return Eigen::Vector2d(p_WI_m.z(), p_WI_m.x());
}

Eigen::Vector3d RobotPositionInW(const Eigen::Vector2d& p_WE_m, const PolicyOptions& options) {
  // x^WE is parallel to z^W and y^WE to x^W; the robot stands on WE's floor plane.
  return options.p_W_WE_m + Eigen::Vector3d(p_WE_m.y(), 0.0, p_WE_m.x());
}

ThresholdCrossed MoveThresholdCrossed(const Eigen::Vector2d& displacement_WE_m,
                                      const PolicyOptions& options) {
  if (std::abs(displacement_WE_m.x()) >= options.min_longitudinal_move_m - kThresholdTolerance_m) {
    return ThresholdCrossed::kLongitudinal;
  }
  if (std::abs(displacement_WE_m.y()) >= options.min_lateral_move_m - kThresholdTolerance_m) {
    return ThresholdCrossed::kLateral;
  }
  return ThresholdCrossed::kNone;
}

bool RatePermits(core::Timestamp_ns t_ns, const std::optional<core::Timestamp_ns>& last_sent_ns,
                 core::Timestamp_ns period_ns) {
  return !last_sent_ns || t_ns - *last_sent_ns >= period_ns - kRateTolerance_ns;
}

bool SlowDownDue(const std::optional<double>& last_move_speed_mps, double speed_mps) {
  return last_move_speed_mps && speed_mps < *last_move_speed_mps;
}

CommandPolicy::CommandPolicy(const PolicyOptions& options)
    : options_(options),
      move_period_ns_(core::SecondsToNanoseconds(options.move_period_s)),
      head_period_ns_(core::SecondsToNanoseconds(options.head_period_s)),
      resume_after_fault_ns_(core::SecondsToNanoseconds(options.resume_after_fault_s)) {}

std::vector<CommandDecision> CommandPolicy::Decide(const PoseInput& pose) {
  std::vector<CommandDecision> decisions;
  Decide(pose, &decisions);
  return decisions;
}

std::optional<DecisionReason> CommandPolicy::FaultOf(const PoseInput& pose,
                                                     const Eigen::Vector2d& target) const {
  // The operator's stop before anything the estimator says: it is a person's decision, and it
  // must hold whatever the estimate does meanwhile.
  if (pose.operator_stop) return DecisionReason::kOperatorStop;
  // The estimator's own verdict first: it explains a garbage pose better than the pose does.
  if (const std::optional<DecisionReason> verdict = HealthFault(pose.health)) return verdict;
  if (!PoseIsFinite(pose)) return DecisionReason::kNonFinitePose;
  if (std::abs(target.x()) > options_.max_target_abs_m ||
      std::abs(target.y()) > options_.max_target_abs_m) {
    return DecisionReason::kOutsideWorkspace;
  }
  return std::nullopt;
}

void CommandPolicy::Decide(const PoseInput& pose, std::vector<CommandDecision>* decisions) {
  const std::size_t first = decisions->size();
  DecideRules(pose, decisions);
  // Each decision records the verdict it was made under (commands.csv's health column).
  for (std::size_t i = first; i < decisions->size(); ++i) (*decisions)[i].health = pose.health;
}

void CommandPolicy::DecideRules(const PoseInput& pose, std::vector<CommandDecision>* decisions) {
  const core::Timestamp_ns t = pose.t_ns;
  if (shut_down_) {
    decisions->push_back(Suppressed(t, CommandKind::kMove, DecisionReason::kShutdown));
    decisions->push_back(Suppressed(t, CommandKind::kHead, DecisionReason::kShutdown));
    return;
  }
  // A pose older than one already decided on would make the rate limits meaningless; it is
  // logged and otherwise ignored (the state stays as it was).
  if (last_t_ns_ && t < *last_t_ns_) {
    decisions->push_back(Suppressed(t, CommandKind::kMove, DecisionReason::kTimeBackwards));
    decisions->push_back(Suppressed(t, CommandKind::kHead, DecisionReason::kTimeBackwards));
    return;
  }
  last_t_ns_ = t;
  last_health_ = pose.health;

  const Eigen::Vector2d target_WE_m = MoveTargetOf(pose.p_WI_m);
  const std::optional<DecisionReason> fault = FaultOf(pose, target_WE_m);
  if (fault) {
    // Stop once when a fault begins; while it lasts, nothing else goes out.
    if (!in_fault_) {
      decisions->push_back(StopDecision(t, *fault));
      in_fault_ = true;
      resume_pending_ = true;
    }
    if (StartsResumeHold(*fault, pose.health)) resume_hold_ = true;
    tracking_since_ns_.reset();
    decisions->push_back(Suppressed(t, CommandKind::kMove, *fault));
    decisions->push_back(Suppressed(t, CommandKind::kHead, *fault));
    return;
  }
  in_fault_ = false;
  if (pose.health == EstimateHealth::kVerifyingBootstrap) {
    // A start on probation may still be a spurious one: nothing moves the robot until the
    // estimator has verified it (a withdrawal then only stops a robot that stood still).
    decisions->push_back(Suppressed(t, CommandKind::kMove, DecisionReason::kBootstrapHold));
    decisions->push_back(Suppressed(t, CommandKind::kHead, DecisionReason::kBootstrapHold));
    tracking_since_ns_.reset();
    return;
  }
  if (resume_hold_) {
    // Back from a fault: the estimate must first keep tracking (not merely doubtful) for
    // resume_after_fault_s without a break.
    if (pose.health != EstimateHealth::kTracking) {
      tracking_since_ns_.reset();
    } else if (!tracking_since_ns_) {
      tracking_since_ns_ = t;
    }
    if (ResumeHoldLasts(t, tracking_since_ns_, resume_after_fault_ns_)) {
      decisions->push_back(Suppressed(t, CommandKind::kMove, DecisionReason::kResumeHold));
      decisions->push_back(Suppressed(t, CommandKind::kHead, DecisionReason::kResumeHold));
      return;
    }
    resume_hold_ = false;
  }
  decisions->push_back(DecideMove(t, target_WE_m, pose.health));
  decisions->push_back(DecideHead(t, pose.q_WI));
}

CommandDecision CommandPolicy::DecideMove(core::Timestamp_ns t_ns,
                                          const Eigen::Vector2d& target_WE_m,
                                          EstimateHealth health) {
  CommandDecision d;
  d.t_ns = t_ns;
  d.command =
      RobotCommand::MoveTo(target_WE_m.x(), target_WE_m.y(), MoveSpeed_mps(health, options_));
  d.has_values = true;
  if (!RatePermits(t_ns, last_move_sent_ns_, move_period_ns_)) {
    d.reason = DecisionReason::kRateLimit;
    return d;
  }
  if (resume_pending_) {
    d.reason = DecisionReason::kResumeAfterStop;
  } else if (SlowDownDue(last_move_speed_mps_, d.command.max_speed_mps)) {
    d.reason = DecisionReason::kSlowDown;
  } else {
    switch (MoveThresholdCrossed(target_WE_m - last_target_WE_m_, options_)) {
      case ThresholdCrossed::kLongitudinal: d.reason = DecisionReason::kMovedLongitudinal; break;
      case ThresholdCrossed::kLateral: d.reason = DecisionReason::kMovedLateral; break;
      case ThresholdCrossed::kNone: d.reason = DecisionReason::kBelowThreshold; return d;
    }
  }
  d.sent = true;
  last_move_sent_ns_ = t_ns;
  last_target_WE_m_ = target_WE_m;
  last_move_speed_mps_ = d.command.max_speed_mps;
  resume_pending_ = false;
  return d;
}

CommandDecision CommandPolicy::DecideHead(core::Timestamp_ns t_ns, const Eigen::Quaterniond& q_WI) {
  const core::YawPitch yaw_pitch = core::YawPitchOf(q_WI);
  // The paper: outside the movable range, the nearest reachable angle.
  const double pan_rad = std::clamp(yaw_pitch.yaw_rad, options_.pan_min_rad, options_.pan_max_rad);
  const double tilt_rad =
      std::clamp(yaw_pitch.pitch_rad, options_.tilt_min_rad, options_.tilt_max_rad);
  CommandDecision d;
  d.t_ns = t_ns;
  d.command = RobotCommand::Head(pan_rad, tilt_rad);
  d.has_values = true;
  if (!RatePermits(t_ns, last_head_sent_ns_, head_period_ns_)) {
    d.reason = DecisionReason::kRateLimit;
    return d;
  }
  const bool clamped = pan_rad != yaw_pitch.yaw_rad || tilt_rad != yaw_pitch.pitch_rad;
  d.reason = clamped ? DecisionReason::kHeadClamped : DecisionReason::kHeadPeriod;
  d.sent = true;
  last_head_sent_ns_ = t_ns;
  return d;
}

CommandDecision CommandPolicy::Shutdown(core::Timestamp_ns t_ns) {
  shut_down_ = true;
  CommandDecision stop = StopDecision(t_ns, DecisionReason::kShutdown);
  stop.health = last_health_;
  return stop;
}

}  // namespace mimic::robot
