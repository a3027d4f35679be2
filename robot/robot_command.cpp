#include "robot/robot_command.h"

#include <cmath>

#include "core/number_format.h"

namespace mimic::robot {

namespace {

using core::FormatExact;

// "" when `value` is finite and in [lo, hi]; otherwise the reason naming `field`.
std::string CheckValue(const char* field, double value, double lo, double hi) {
  if (!std::isfinite(value)) return std::string(kReasonNonFinite) + ": " + field;
  if (value < lo || value > hi) {
    return std::string(kReasonOutOfRange) + ": " + field + " " + FormatExact(value) + " not in [" +
           FormatExact(lo) + ", " + FormatExact(hi) + "]";
  }
  return "";
}

std::string CheckMove(const RobotCommand& c, const CommandLimits& limits) {
  std::string reason = CheckValue("x", c.x_m, -limits.max_target_abs_m, limits.max_target_abs_m);
  if (reason.empty()) {
    reason = CheckValue("y", c.y_m, -limits.max_target_abs_m, limits.max_target_abs_m);
  }
  if (reason.empty() && !std::isfinite(c.max_speed_mps)) {
    reason = std::string(kReasonNonFinite) + ": max_speed";
  }
  // Zero would be a move that never arrives: the interval is open at 0.
  if (reason.empty() && (c.max_speed_mps <= 0.0 || c.max_speed_mps > limits.max_speed_mps)) {
    reason = std::string(kReasonOutOfRange) + ": max_speed " + FormatExact(c.max_speed_mps) +
             " not in (0, " + FormatExact(limits.max_speed_mps) + "]";
  }
  return reason;
}

std::string CheckHead(const RobotCommand& c, const CommandLimits& limits) {
  std::string reason = CheckValue("pan", c.pan_rad, limits.pan_min_rad, limits.pan_max_rad);
  if (reason.empty())
    reason = CheckValue("tilt", c.tilt_rad, limits.tilt_min_rad, limits.tilt_max_rad);
  return reason;
}

}  // namespace

std::string CommandKindName(CommandKind kind) {
  switch (kind) {
    case CommandKind::kMove: return "move";
    case CommandKind::kHead: return "head";
    case CommandKind::kStop: return "stop";
  }
  return "unknown";
}

bool ParseCommandKind(const std::string& name, CommandKind* kind) {
  for (CommandKind k : {CommandKind::kMove, CommandKind::kHead, CommandKind::kStop}) {
    if (name == CommandKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

RobotCommand RobotCommand::MoveTo(double x_m, double y_m, double max_speed_mps) {
  RobotCommand c;
  c.kind = CommandKind::kMove;
  c.x_m = x_m;
  c.y_m = y_m;
  c.max_speed_mps = max_speed_mps;
  return c;
}

RobotCommand RobotCommand::Head(double pan_rad, double tilt_rad) {
  RobotCommand c;
  c.kind = CommandKind::kHead;
  c.pan_rad = pan_rad;
  c.tilt_rad = tilt_rad;
  return c;
}

RobotCommand RobotCommand::Stop() { return RobotCommand(); }

std::string ValidateCommand(const RobotCommand& command, const CommandLimits& limits) {
  switch (command.kind) {
    case CommandKind::kMove: return CheckMove(command, limits);
    case CommandKind::kHead: return CheckHead(command, limits);
    case CommandKind::kStop: return "";
  }
  return "unknown command kind";
}

std::string LimitsExceeding(const CommandLimits& inner, const CommandLimits& outer) {
  auto above = [](const char* name, double a, double b) {
    return std::string(name) + " " + FormatExact(a) + " > " + FormatExact(b);
  };
  auto below = [](const char* name, double a, double b) {
    return std::string(name) + " " + FormatExact(a) + " < " + FormatExact(b);
  };
  if (inner.max_target_abs_m > outer.max_target_abs_m) {
    return above("max_target", inner.max_target_abs_m, outer.max_target_abs_m);
  }
  if (inner.max_speed_mps > outer.max_speed_mps) {
    return above("max_speed", inner.max_speed_mps, outer.max_speed_mps);
  }
  if (inner.pan_min_rad < outer.pan_min_rad)
    return below("pan_min", inner.pan_min_rad, outer.pan_min_rad);
  if (inner.pan_max_rad > outer.pan_max_rad)
    return above("pan_max", inner.pan_max_rad, outer.pan_max_rad);
  if (inner.tilt_min_rad < outer.tilt_min_rad) {
    return below("tilt_min", inner.tilt_min_rad, outer.tilt_min_rad);
  }
  if (inner.tilt_max_rad > outer.tilt_max_rad) {
    return above("tilt_max", inner.tilt_max_rad, outer.tilt_max_rad);
  }
  return "";
}

}  // namespace mimic::robot
