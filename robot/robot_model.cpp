#include "robot/robot_model.h"

#include <algorithm>
#include <cmath>

namespace mimic::robot {

using core::Range;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// A pan beyond half a turn either way, or a tilt beyond vertical, is not a head's range.
constexpr double kMaxPanMagnitude_rad = kPi;
constexpr double kMaxTiltMagnitude_rad = kPi / 2.0;
// The braking profile plans with this fraction of max_decel_mps2, keeping the rest in reserve
// so the discrete steps can always follow it (the base then stops within the tolerance).
constexpr double kPlanningDecelFraction = 0.5;

// Moves `value` toward `target` by at most `max_step`.
double StepToward(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}

}  // namespace

double WrapAngle_rad(double angle_rad) {
  double a = std::fmod(angle_rad, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

std::string BaseModeName(BaseMode mode) {
  switch (mode) {
    case BaseMode::kIdle: return "idle";
    case BaseMode::kBraking: return "braking";
    case BaseMode::kTurning: return "turning";
    case BaseMode::kDriving: return "driving";
  }
  return "unknown";
}

RobotModelOptions LoadRobotModelOptions(const core::ConfigNode& node) {
  RobotModelOptions o;
  if (node.Has("base")) {
    const core::ConfigNode base = node.Section("base");
    o.max_speed_mps = base.GetDouble("max_speed_mps", o.max_speed_mps, Range::Positive());
    o.max_accel_mps2 = base.GetDouble("max_accel_mps2", o.max_accel_mps2, Range::Positive());
    o.max_decel_mps2 = base.GetDouble("max_decel_mps2", o.max_decel_mps2, Range::Positive());
    o.max_turn_rate_radps =
        base.GetDouble("max_turn_rate_radps", o.max_turn_rate_radps, Range::Positive());
    o.max_turn_accel_radps2 =
        base.GetDouble("max_turn_accel_radps2", o.max_turn_accel_radps2, Range::Positive());
    o.heading_tolerance_rad =
        base.GetDouble("heading_tolerance_rad", o.heading_tolerance_rad, Range::Between(0.0, kPi));
    o.replan_heading_rad =
        base.GetDouble("replan_heading_rad", o.replan_heading_rad, Range::Between(0.0, kPi));
    o.heading_gain_per_s =
        base.GetDouble("heading_gain_per_s", o.heading_gain_per_s, Range::AtLeast(0.0));
    o.arrival_tolerance_m =
        base.GetDouble("arrival_tolerance_m", o.arrival_tolerance_m, Range::Positive());
    o.max_target_abs_m = base.GetDouble("max_target_abs_m", o.max_target_abs_m, Range::Positive());
    if (o.replan_heading_rad <= o.heading_tolerance_rad) {
      base.Fail("replan_heading_rad", "must exceed heading_tolerance_rad");
    }
  }
  if (node.Has("head")) {
    const core::ConfigNode head = node.Section("head");
    const Range pan_range = Range::Between(-kMaxPanMagnitude_rad, kMaxPanMagnitude_rad);
    const Range tilt_range = Range::Between(-kMaxTiltMagnitude_rad, kMaxTiltMagnitude_rad);
    o.pan_min_rad = head.GetDouble("pan_min_rad", o.pan_min_rad, pan_range);
    o.pan_max_rad = head.GetDouble("pan_max_rad", o.pan_max_rad, pan_range);
    o.tilt_min_rad = head.GetDouble("tilt_min_rad", o.tilt_min_rad, tilt_range);
    o.tilt_max_rad = head.GetDouble("tilt_max_rad", o.tilt_max_rad, tilt_range);
    o.head_max_rate_radps =
        head.GetDouble("max_rate_radps", o.head_max_rate_radps, Range::Positive());
    if (o.pan_min_rad >= o.pan_max_rad) head.Fail("pan_max_rad", "must exceed pan_min_rad");
    if (o.tilt_min_rad >= o.tilt_max_rad) head.Fail("tilt_max_rad", "must exceed tilt_min_rad");
    if (o.pan_min_rad > 0.0 || o.pan_max_rad < 0.0 || o.tilt_min_rad > 0.0 ||
        o.tilt_max_rad < 0.0) {
      head.Fail("pan_min_rad", "the range must contain the head's start pose (0, 0)");
    }
  }
  return o;
}

RobotModel::RobotModel(const RobotModelOptions& options) : options_(options) {}

CommandLimits RobotModel::limits() const {
  CommandLimits l;
  l.max_target_abs_m = options_.max_target_abs_m;
  l.max_speed_mps = options_.max_speed_mps;
  l.pan_min_rad = options_.pan_min_rad;
  l.pan_max_rad = options_.pan_max_rad;
  l.tilt_min_rad = options_.tilt_min_rad;
  l.tilt_max_rad = options_.tilt_max_rad;
  return l;
}

void RobotModel::MoveTo(const Eigen::Vector2d& target_WE_m, double max_speed_mps) {
  const double limit_m = options_.max_target_abs_m;
  state_.target_WE_m = target_WE_m.cwiseMax(-limit_m).cwiseMin(limit_m);
  state_.target_max_speed_mps = std::clamp(max_speed_mps, 0.0, options_.max_speed_mps);
  state_.has_target = true;
  // A new target is approached from a fresh decision: turn first unless already facing it.
  if (state_.mode != BaseMode::kDriving) state_.mode = BaseMode::kTurning;
}

void RobotModel::SetHead(double pan_rad, double tilt_rad) {
  state_.pan_target_rad = std::clamp(pan_rad, options_.pan_min_rad, options_.pan_max_rad);
  state_.tilt_target_rad = std::clamp(tilt_rad, options_.tilt_min_rad, options_.tilt_max_rad);
}

void RobotModel::Stop() {
  state_.has_target = false;
  state_.mode = state_.moving() ? BaseMode::kBraking : BaseMode::kIdle;
  state_.pan_target_rad = state_.pan_rad;
  state_.tilt_target_rad = state_.tilt_rad;
}

void RobotModel::SetPose(const Eigen::Vector2d& p_WE_m, double yaw_rad) {
  if (!p_WE_m.allFinite() || !std::isfinite(yaw_rad)) return;
  state_.p_WE_m = p_WE_m;
  state_.yaw_rad = WrapAngle_rad(yaw_rad);
}

void RobotModel::Step(double dt_s) {
  StepBase(dt_s);
  StepHead(dt_s);
}

void RobotModel::ApproachSpeed(double v_target_mps, double dt_s) {
  const double limit_mps2 =
      v_target_mps > state_.v_mps ? options_.max_accel_mps2 : options_.max_decel_mps2;
  state_.v_mps = std::max(0.0, StepToward(state_.v_mps, v_target_mps, limit_mps2 * dt_s));
}

void RobotModel::ApproachTurnRate(double omega_target_radps, double dt_s) {
  state_.omega_radps =
      StepToward(state_.omega_radps, omega_target_radps, options_.max_turn_accel_radps2 * dt_s);
}

void RobotModel::StepBase(double dt_s) {
  RobotModelState& s = state_;
  double v_target_mps = 0.0;
  double omega_target_radps = 0.0;
  if (s.has_target) {
    const Eigen::Vector2d to_target = s.target_WE_m - s.p_WE_m;
    const double distance_m = to_target.norm();
    const double bearing_error_rad =
        WrapAngle_rad(std::atan2(to_target.y(), to_target.x()) - s.yaw_rad);
    if (distance_m <= options_.arrival_tolerance_m) {
      s.has_target = false;
      s.mode = BaseMode::kBraking;
    } else if (s.mode == BaseMode::kDriving &&
               std::abs(bearing_error_rad) > options_.replan_heading_rad) {
      s.mode = BaseMode::kTurning;
    } else if (s.mode == BaseMode::kTurning && s.v_mps == 0.0 &&
               std::abs(bearing_error_rad) <= options_.heading_tolerance_rad) {
      s.mode = BaseMode::kDriving;
    }
    if (s.mode == BaseMode::kTurning && s.v_mps == 0.0) {
      // On the spot, on a profile that can brake to zero turn rate exactly at the bearing.
      const double rate_radps =
          std::min(options_.max_turn_rate_radps,
                   std::sqrt(2.0 * options_.max_turn_accel_radps2 * std::abs(bearing_error_rad)));
      omega_target_radps = std::copysign(rate_radps, bearing_error_rad);
    } else if (s.mode == BaseMode::kDriving) {
      const double braking_mps =
          std::sqrt(2.0 * kPlanningDecelFraction * options_.max_decel_mps2 * distance_m);
      v_target_mps = std::min(s.target_max_speed_mps, braking_mps);
      omega_target_radps = std::clamp(options_.heading_gain_per_s * bearing_error_rad,
                                      -options_.max_turn_rate_radps, options_.max_turn_rate_radps);
    }
    // kTurning while still rolling: both targets stay zero, so it brakes straight ahead first.
  }
  ApproachSpeed(v_target_mps, dt_s);
  ApproachTurnRate(omega_target_radps, dt_s);
  // Along the heading only (the base cannot move sideways), at the heading the step began with.
  s.p_WE_m += s.v_mps * dt_s * Eigen::Vector2d(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
  s.yaw_rad = WrapAngle_rad(s.yaw_rad + s.omega_radps * dt_s);
  if (!s.has_target && !s.moving()) s.mode = BaseMode::kIdle;
}

void RobotModel::StepHead(double dt_s) {
  const double max_step_rad = options_.head_max_rate_radps * dt_s;
  state_.pan_rad = StepToward(state_.pan_rad, state_.pan_target_rad, max_step_rad);
  state_.tilt_rad = StepToward(state_.tilt_rad, state_.tilt_target_rad, max_step_rad);
}

}  // namespace mimic::robot
