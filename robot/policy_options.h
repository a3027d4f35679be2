#pragma once
// Options of the command policy that turns the interface's pose into robot commands
// (paper Sec. IV.C). Defaults are the paper's; the config file's `robot:` section overrides
// them (configs/paper.yaml documents each key).

#include <Eigen/Core>

#include "core/config.h"
#include "robot/link_options.h"
#include "robot/robot_command.h"

namespace mimic::robot {

struct PolicyOptions {
  // The paper sends a move every 32 frames at 30 Hz and a head command every 16 frames.
  double move_period_s = 32.0 / 30.0;
  double head_period_s = 16.0 / 30.0;
  // A move is sent only when the interface has moved at least this far since the last target
  // sent, along the robot's longitudinal (x^WE) or lateral (y^WE) axis.
  double min_longitudinal_move_m = 0.2;
  double min_lateral_move_m = 0.8;
  double max_speed_mps = 0.3;  // maximum base speed sent with each move
  // While the consistency monitor doubts the estimate (EstimateHealth::kDoubtful), each move is
  // sent with max_speed_mps times this, in (0, 1]: the robot keeps following but covers less
  // ground on a target that may be wrong. An inconsistent filter stops it instead.
  double doubtful_speed_scale = 0.5;
  // The head's movable range; targets outside it are clamped to the nearest reachable angle.
  double pan_min_rad = -1.5708;   // -90 deg (right)
  double pan_max_rad = 1.5708;    // +90 deg (left)
  double tilt_min_rad = -0.5236;  // -30 deg (down)
  double tilt_max_rad = 0.5236;   // +30 deg (up)
  // Origin of the robot frame WE expressed in W (the robot starts 1.5 m to the user's right,
  // on the floor); its axes are x^WE || z^W, y^WE || x^W.
  Eigen::Vector3d p_W_WE_m = Eigen::Vector3d(-1.5, -1.5, 0.0);
  // The workspace: a move target beyond this along x^WE or y^WE is not a user walking but a
  // diverged estimate, so the policy stops the robot instead (docs/robot.md).
  double max_target_abs_m = 10.0;
  // After the estimate failed (tracking lost, filter unhealthy, inconsistent, a non-finite pose
  // or one outside the workspace), the robot moves again only once the estimate has been
  // tracking, neither doubtful nor on probation, for this long [s]: a pose just recovered may
  // still be a wrong one (docs/robot.md, "Resuming after a fault"). 0: at once.
  double resume_after_fault_s = 1.0;
  // The network link to the robot (`robot: link:` in the config).
  LinkOptions link;
};

// The limits the client checks every command against before it leaves: the policy's own
// ranges (the robot announces its own in its hello; docs/robot-protocol.md).
CommandLimits PolicyCommandLimits(const PolicyOptions& options);

// Fills and validates the options from the `robot:` section; throws core::Error naming the
// file and key on a wrong type, an out-of-range value or inconsistent values.
PolicyOptions LoadPolicyOptions(const core::ConfigNode& node);

}  // namespace mimic::robot
