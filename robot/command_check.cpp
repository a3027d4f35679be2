#include "robot/command_check.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/number_format.h"
#include "robot/command_log.h"

namespace mimic::robot {

namespace {

using core::FormatExact;
using core::Timestamp_ns;

bool IsFaultReason(DecisionReason r) { return IsStopReason(r) && r != DecisionReason::kShutdown; }

// True for the fault reasons that only the estimator's verdict gives (HealthFault's values).
bool IsHealthFaultReason(DecisionReason r) {
  return r == DecisionReason::kTrackingLost || r == DecisionReason::kFilterUnhealthy ||
         r == DecisionReason::kInconsistent || r == DecisionReason::kWaitingForKnownFeatures;
}

// Replays the rows with the policy's state, collecting what does not fit.
class Checker {
 public:
  explicit Checker(const PolicyOptions& options)
      : options_(options),
        limits_(PolicyCommandLimits(options)),
        move_period_ns_(core::SecondsToNanoseconds(options.move_period_s)),
        head_period_ns_(core::SecondsToNanoseconds(options.head_period_s)),
        resume_after_fault_ns_(core::SecondsToNanoseconds(options.resume_after_fault_s)) {}

  void Row(int row, const CommandDecision& d) {
    row_ = row;
    t_ns_ = d.t_ns;
    if (d.reason == DecisionReason::kLinkRejected) {
      Violation("the link refused a " + CommandKindName(d.command.kind) +
                " the policy sent (the policy's limits exceed the robot's)");
      return;
    }
    if (d.reason == DecisionReason::kTimeBackwards) {
      if (d.sent || d.command.kind == CommandKind::kStop)
        Violation("time_backwards must be a suppressed move or head");
      if (!last_t_ns_ || d.t_ns >= *last_t_ns_)
        Violation("reason time_backwards, but the time did not go back");
      return;
    }
    if (last_t_ns_ && d.t_ns < *last_t_ns_) {
      Violation("timestamp goes backwards from " + std::to_string(*last_t_ns_));
    }
    last_t_ns_ = std::max(last_t_ns_.value_or(d.t_ns), d.t_ns);
    if (d.has_values && !ValuesFinite(d.command)) Violation("a value is not finite");
    if (shut_down_) {
      if (d.sent)
        Violation("a " + CommandKindName(d.command.kind) + " was sent after the shutdown stop");
      if (d.reason != DecisionReason::kShutdown)
        Violation("after shutdown every decision has reason shutdown");
      return;
    }
    HealthVerdict(d);
    switch (d.command.kind) {
      case CommandKind::kStop: Stop(d); break;
      case CommandKind::kMove: Move(d); break;
      case CommandKind::kHead: Head(d); break;
    }
  }

  std::vector<std::string> TakeViolations() { return std::move(violations_); }

 private:
  static bool ValuesFinite(const RobotCommand& c) {
    return std::isfinite(c.x_m) && std::isfinite(c.y_m) && std::isfinite(c.max_speed_mps) &&
           std::isfinite(c.pan_rad) && std::isfinite(c.tilt_rad);
  }

  void Violation(const std::string& message) {
    violations_.push_back("row " + std::to_string(row_) + " (t_ns " + std::to_string(t_ns_) +
                          "): " + message);
  }

  // The estimator's verdict comes before every other rule: a verdict that calls for a stop
  // (tracking lost, filter unhealthy, inconsistent) gives its own reason to every row it
  // covers, and those reasons come from no other verdict. With the fault rules below this
  // makes an inconsistent filter stop the robot at once and send nothing while it lasts.
  void HealthVerdict(const CommandDecision& d) {
    // The shutdown stop is the caller's, whatever the last verdict was; the operator's stop
    // overrides every verdict (CommandPolicy::FaultOf).
    if (d.reason == DecisionReason::kShutdown || d.reason == DecisionReason::kOperatorStop) return;
    const std::optional<DecisionReason> required = HealthFault(d.health);
    // A bootstrap on probation holds every move and head, and only it does.
    const bool on_probation = d.health == EstimateHealth::kVerifyingBootstrap;
    if (on_probation && d.reason != DecisionReason::kBootstrapHold) {
      Violation("health verifying_bootstrap requires reason bootstrap_hold, not " +
                DecisionReasonName(d.reason));
    } else if (!on_probation && d.reason == DecisionReason::kBootstrapHold) {
      Violation("reason bootstrap_hold under health " + EstimateHealthName(d.health));
    } else if (required && d.reason != *required) {
      Violation("health " + EstimateHealthName(d.health) + " requires reason " +
                DecisionReasonName(*required) + ", not " + DecisionReasonName(d.reason));
    } else if (!required && IsHealthFaultReason(d.reason)) {
      Violation("reason " + DecisionReasonName(d.reason) + " under health " +
                EstimateHealthName(d.health));
    }
  }

  void Stop(const CommandDecision& d) {
    if (!IsStopReason(d.reason)) {
      Violation("a stop with reason " + DecisionReasonName(d.reason));
      return;
    }
    if (d.reason == DecisionReason::kShutdown) {
      shut_down_ = true;
      return;
    }
    if (in_fault_) Violation("a second stop in the same fault");
    in_fault_ = true;
    resume_pending_ = true;
    StartResumeHold(d);
  }

  // An estimator fault starts the resume hold (StartsResumeHold), and every fault row restarts
  // its clock.
  void StartResumeHold(const CommandDecision& d) {
    if (StartsResumeHold(d.reason, d.health)) resume_hold_ = true;
    tracking_since_ns_.reset();
  }

  // After an estimator fault, the rows until the estimate has been tracking for
  // resume_after_fault_s are resume_hold (suppressed) and only they are. True when the row
  // was held.
  bool ResumeHoldRow(const CommandDecision& d) {
    if (resume_hold_) {
      if (d.health != EstimateHealth::kTracking) {
        tracking_since_ns_.reset();
      } else if (!tracking_since_ns_) {
        tracking_since_ns_ = d.t_ns;
      }
      if (!ResumeHoldLasts(d.t_ns, tracking_since_ns_, resume_after_fault_ns_)) resume_hold_ = false;
    }
    if (!resume_hold_) {
      if (d.reason == DecisionReason::kResumeHold)
        Violation("resume_hold without a fault before it, or after resume_after_fault_s of tracking");
      return false;
    }
    if (d.reason != DecisionReason::kResumeHold || d.sent) {
      Violation("a " + CommandKindName(d.command.kind) + " " + (d.sent ? "sent" : "suppressed as " +
                DecisionReasonName(d.reason)) + " before the estimate had been tracking for resume_after_fault_s " +
                FormatExact(options_.resume_after_fault_s) + " after a fault (resume_hold)");
    }
    return true;
  }

  // Rows whose reason is a fault: nothing sent, and a stop must have begun the fault. True when
  // the row was one.
  bool FaultRow(const CommandDecision& d) {
    if (d.reason == DecisionReason::kShutdown) {
      Violation("reason shutdown before the shutdown stop");
      return true;
    }
    if (!IsFaultReason(d.reason)) return false;
    StartResumeHold(d);
    if (d.sent)
      Violation("a " + CommandKindName(d.command.kind) + " sent during " +
                DecisionReasonName(d.reason));
    if (!in_fault_) Violation(DecisionReasonName(d.reason) + " without a stop before it");
    return true;
  }

  bool RateAllows(const std::optional<Timestamp_ns>& last_sent_ns, Timestamp_ns period_ns) const {
    return RatePermits(t_ns_, last_sent_ns, period_ns);
  }

  std::string SinceText(const std::optional<Timestamp_ns>& last_sent_ns) const {
    return FormatExact(core::NanosecondsToSeconds(t_ns_ - *last_sent_ns)) + " s";
  }

  // A row held for the bootstrap's probation: suppressed, and no fault goes on (true when the
  // row was one).
  bool HoldRow(const CommandDecision& d) {
    if (d.reason != DecisionReason::kBootstrapHold) return false;
    if (d.sent) Violation("a " + CommandKindName(d.command.kind) + " sent during bootstrap_hold");
    in_fault_ = false;
    tracking_since_ns_.reset();
    return true;
  }

  void Move(const CommandDecision& d) {
    if (FaultRow(d) || HoldRow(d)) return;
    in_fault_ = false;
    if (ResumeHoldRow(d)) return;
    const bool rate_ok = RateAllows(last_move_sent_ns_, move_period_ns_);
    const Eigen::Vector2d target(d.command.x_m, d.command.y_m);
    const ThresholdCrossed crossed =
        d.has_values ? MoveThresholdCrossed(target - last_target_WE_m_, options_)
                     : ThresholdCrossed::kNone;
    if (!d.sent) {
      if (d.reason == DecisionReason::kRateLimit) {
        if (rate_ok) Violation("move suppressed for rate_limit, but move_period_s had elapsed");
      } else if (d.reason == DecisionReason::kBelowThreshold) {
        if (!rate_ok)
          Violation("move suppressed below_threshold inside move_period_s (reason is rate_limit)");
        if (resume_pending_)
          Violation(
              "move suppressed below_threshold, but the first move after a stop is always sent");
        if (d.has_values && SlowDownDue(last_move_speed_mps_, d.command.max_speed_mps))
          Violation("move suppressed below_threshold, but its lower speed calls for slow_down");
        if (!d.has_values) Violation("move suppressed below_threshold without its target");
        if (crossed != ThresholdCrossed::kNone)
          Violation("move suppressed below_threshold, but a threshold was crossed");
      } else {
        Violation("a suppressed move with reason " + DecisionReasonName(d.reason));
      }
      return;
    }
    const std::string invalid = ValidateCommand(d.command, limits_);
    if (!invalid.empty()) Violation("sent move is invalid: " + invalid);
    const double expected_speed_mps = MoveSpeed_mps(d.health, options_);
    if (d.command.max_speed_mps != expected_speed_mps) {
      Violation("sent move has max_speed_mps " + FormatExact(d.command.max_speed_mps) +
                ", expected " + FormatExact(expected_speed_mps) + " under health " +
                EstimateHealthName(d.health));
    }
    if (!rate_ok) {
      Violation("move sent " + SinceText(last_move_sent_ns_) +
                " after the previous one, below move_period_s " +
                FormatExact(options_.move_period_s));
    }
    switch (d.reason) {
      case DecisionReason::kResumeAfterStop:
        if (!resume_pending_) Violation("move sent as resume_after_stop without a stop before it");
        break;
      case DecisionReason::kSlowDown:
        if (resume_pending_)
          Violation("the first move after a stop must have reason resume_after_stop");
        if (!SlowDownDue(last_move_speed_mps_, d.command.max_speed_mps))
          Violation("move sent as slow_down, but the last move was not faster");
        break;
      case DecisionReason::kMovedLongitudinal:
      case DecisionReason::kMovedLateral: {
        if (resume_pending_)
          Violation("the first move after a stop must have reason resume_after_stop");
        if (SlowDownDue(last_move_speed_mps_, d.command.max_speed_mps))
          Violation("move sent as " + DecisionReasonName(d.reason) +
                    ", but its lower speed calls for slow_down");
        const ThresholdCrossed claimed = d.reason == DecisionReason::kMovedLongitudinal
                                             ? ThresholdCrossed::kLongitudinal
                                             : ThresholdCrossed::kLateral;
        if (crossed != claimed) {
          const Eigen::Vector2d delta = target - last_target_WE_m_;
          Violation("move sent as " + DecisionReasonName(d.reason) + " after moving (" +
                    FormatExact(delta.x()) + ", " + FormatExact(delta.y()) +
                    ") m since the last target (thresholds " +
                    FormatExact(options_.min_longitudinal_move_m) + ", " +
                    FormatExact(options_.min_lateral_move_m) + " m)");
        }
        break;
      }
      default: Violation("a sent move with reason " + DecisionReasonName(d.reason));
    }
    last_move_sent_ns_ = t_ns_;
    last_target_WE_m_ = target;
    last_move_speed_mps_ = d.command.max_speed_mps;
    resume_pending_ = false;
  }

  void Head(const CommandDecision& d) {
    if (FaultRow(d) || HoldRow(d)) return;
    in_fault_ = false;
    if (ResumeHoldRow(d)) return;
    const bool rate_ok = RateAllows(last_head_sent_ns_, head_period_ns_);
    if (d.has_values) {
      const std::string invalid = ValidateCommand(d.command, limits_);
      if (!invalid.empty()) Violation("head target outside the head's range: " + invalid);
    }
    if (!d.sent) {
      if (d.reason != DecisionReason::kRateLimit) {
        Violation("a suppressed head with reason " + DecisionReasonName(d.reason));
      } else if (rate_ok) {
        Violation("head suppressed for rate_limit, but head_period_s had elapsed");
      }
      return;
    }
    if (!rate_ok) {
      Violation("head sent " + SinceText(last_head_sent_ns_) +
                " after the previous one, below head_period_s " +
                FormatExact(options_.head_period_s));
    }
    if (d.reason != DecisionReason::kHeadPeriod && d.reason != DecisionReason::kHeadClamped) {
      Violation("a sent head with reason " + DecisionReasonName(d.reason));
    }
    last_head_sent_ns_ = t_ns_;
  }

  const PolicyOptions& options_;
  const CommandLimits limits_;
  const Timestamp_ns move_period_ns_;
  const Timestamp_ns head_period_ns_;
  const Timestamp_ns resume_after_fault_ns_;

  int row_ = 0;
  Timestamp_ns t_ns_ = 0;
  std::optional<Timestamp_ns> last_t_ns_;
  std::optional<Timestamp_ns> last_move_sent_ns_;
  std::optional<Timestamp_ns> last_head_sent_ns_;
  Eigen::Vector2d last_target_WE_m_ = Eigen::Vector2d::Zero();
  bool in_fault_ = false;
  bool resume_pending_ = false;
  bool resume_hold_ = false;  // after an estimator fault, until tracking for resume_after_fault_s
  std::optional<Timestamp_ns> tracking_since_ns_;
  std::optional<double> last_move_speed_mps_;
  bool shut_down_ = false;
  std::vector<std::string> violations_;
};

}  // namespace

std::vector<std::string> CheckCommands(const std::vector<CommandDecision>& decisions,
                                       const PolicyOptions& options) {
  Checker checker(options);
  for (std::size_t i = 0; i < decisions.size(); ++i)
    checker.Row(static_cast<int>(i) + 1, decisions[i]);
  return checker.TakeViolations();
}

std::vector<std::string> CheckCommandsCsv(const std::string& path, const PolicyOptions& options) {
  std::vector<CommandDecision> decisions;
  try {
    decisions = ReadCommandsCsv(path);
  } catch (const core::Error& e) {
    return {e.what()};
  }
  return CheckCommands(decisions, options);
}

}  // namespace mimic::robot
