#pragma once
// The robot mimic_robot_sim simulates: a two-wheel differential base and a pan/tilt head.
//
// The base cannot move sideways: its velocity is always along its heading. Given a target it
// first brakes to a standstill, turns on the spot until it faces the target, then drives,
// steering gently to hold the bearing, and brakes so as to stop at the target. Speed, linear
// acceleration and deceleration, turn rate and angular acceleration are all limited. The head
// moves each axis toward its target at a limited rate, inside its range.
//
// Pose and targets are in the robot frame WE (x forward at the start, y left, z up); yaw is
// about z^WE, 0 along x^WE. Commands are expected validated (ValidateCommand with limits());
// the model clamps anyway, so it cannot be driven outside its own limits.

#include <Eigen/Core>
#include <string>

#include "core/config.h"
#include "robot/robot_command.h"

namespace mimic::robot {

struct RobotModelOptions {
  // Base.
  double max_speed_mps = 0.3;   // the paper's maximum speed
  double max_accel_mps2 = 0.5;  // speeding up
  double max_decel_mps2 = 1.0;  // braking: 0.3 m/s to standstill in 0.3 s
  double max_turn_rate_radps = 1.0;
  double max_turn_accel_radps2 = 2.0;
  double heading_tolerance_rad = 0.05;  // turning ends (driving begins) this close to the bearing
  double replan_heading_rad = 0.5;      // driving, a target this far off the heading: brake, turn
  double heading_gain_per_s = 2.0;      // steering while driving: turn rate = gain * bearing error
  double arrival_tolerance_m = 0.02;    // a target this close is reached
  double max_target_abs_m = 10.0;       // the workspace: |x^WE|, |y^WE| of a target
  // Head: movable range (pan + left, tilt + up) and rate limit per axis.
  double pan_min_rad = -1.5708;
  double pan_max_rad = 1.5708;
  double tilt_min_rad = -0.5236;
  double tilt_max_rad = 0.5236;
  double head_max_rate_radps = 1.0;
};

// From the `base:` and `head:` sub-sections of `node` (each optional); throws core::Error naming
// the file and key on a wrong type, an out-of-range value or inconsistent values.
RobotModelOptions LoadRobotModelOptions(const core::ConfigNode& node);

enum class BaseMode {
  kIdle,     // no target, standing
  kBraking,  // no target (stopped, or arrived), slowing to a standstill
  kTurning,  // has a target: braking if still moving, then turning on the spot
  kDriving,  // has a target, driving toward it
};
std::string BaseModeName(BaseMode mode);  // "idle", "braking", "turning", "driving"

struct RobotModelState {
  Eigen::Vector2d p_WE_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;      // in (-pi, pi]
  double v_mps = 0.0;        // forward speed, >= 0 (the base never reverses)
  double omega_radps = 0.0;  // turn rate about z^WE
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  BaseMode mode = BaseMode::kIdle;
  bool has_target = false;
  Eigen::Vector2d target_WE_m = Eigen::Vector2d::Zero();
  double target_max_speed_mps = 0.0;
  double pan_target_rad = 0.0;
  double tilt_target_rad = 0.0;

  bool moving() const { return v_mps != 0.0 || omega_radps != 0.0; }
};

class RobotModel {
 public:
  explicit RobotModel(const RobotModelOptions& options);

  // What the model accepts, for ValidateCommand and the robot's hello.
  CommandLimits limits() const;

  void MoveTo(const Eigen::Vector2d& target_WE_m, double max_speed_mps);
  void SetHead(double pan_rad, double tilt_rad);
  // Drops the target and brakes; the head holds where it is.
  void Stop();
  // Replaces the base's pose (a measured one: mimic_ros_bridge's odometry, docs/ros.md); the
  // velocities, the target and the mode stay. Non-finite values are ignored.
  void SetPose(const Eigen::Vector2d& p_WE_m, double yaw_rad);

  // Advances the simulation by dt_s (the simulator uses a fixed step).
  void Step(double dt_s);

  const RobotModelState& state() const { return state_; }
  const RobotModelOptions& options() const { return options_; }

 private:
  void StepBase(double dt_s);
  void StepHead(double dt_s);
  // Brings the speed (turn rate) toward `target` within the acceleration limits.
  void ApproachSpeed(double v_target_mps, double dt_s);
  void ApproachTurnRate(double omega_target_radps, double dt_s);

  RobotModelOptions options_;
  RobotModelState state_;
};

// The angle in (-pi, pi].
double WrapAngle_rad(double angle_rad);

}  // namespace mimic::robot
