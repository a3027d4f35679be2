#pragma once
// The commands a robot understands (docs/robot-protocol.md) and the limits every command must
// satisfy. Both ends check the same limits: the client before a command leaves, the robot on
// receipt, so a non-finite or out-of-range value never moves a motor.

#include <string>

namespace mimic::robot {

enum class CommandKind { kMove, kHead, kStop };

std::string CommandKindName(CommandKind kind);  // "move", "head", "stop"
// False when `name` is none of those.
bool ParseCommandKind(const std::string& name, CommandKind* kind);

struct RobotCommand {
  CommandKind kind = CommandKind::kStop;
  // kMove: the target position (x^WE, y^WE) in the robot frame WE and the base's speed limit
  // for getting there.
  double x_m = 0.0;
  double y_m = 0.0;
  double max_speed_mps = 0.0;
  // kHead: pan about z^WE (positive to the left) and tilt (positive looking up).
  double pan_rad = 0.0;
  double tilt_rad = 0.0;

  static RobotCommand MoveTo(double x_m, double y_m, double max_speed_mps);
  static RobotCommand Head(double pan_rad, double tilt_rad);
  static RobotCommand Stop();
};

// What a robot accepts. A move target must lie in the square |x^WE|, |y^WE| <= max_target_abs_m
// (the workspace: beyond it the estimate has diverged, not the user walked), its speed in
// (0, max_speed_mps]; head angles inside the head's movable range.
struct CommandLimits {
  double max_target_abs_m = 0.0;
  double max_speed_mps = 0.0;
  double pan_min_rad = 0.0;
  double pan_max_rad = 0.0;
  double tilt_min_rad = 0.0;
  double tilt_max_rad = 0.0;
};

// Reason codes shared by ValidateCommand and the protocol's nacks.
inline constexpr char kReasonNonFinite[] = "non_finite";
inline constexpr char kReasonOutOfRange[] = "out_of_range";

// "" when every value of `command` is finite and within `limits`; otherwise the reason, a code
// then detail: "non_finite: x", "out_of_range: pan 2 not in [-1.5708, 1.5708]".
std::string ValidateCommand(const RobotCommand& command, const CommandLimits& limits);

// "" when `inner` lies within `outer` (every command `inner` accepts, `outer` accepts too);
// otherwise what exceeds it, e.g. "pan_max 1.6 > 1.5".
std::string LimitsExceeding(const CommandLimits& inner, const CommandLimits& outer);

}  // namespace mimic::robot
