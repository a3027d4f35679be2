#pragma once
// How the user moves: timed waypoints of the body path and of the look direction, a walking
// gait, and where on the body the interface is worn. Read from the scenario's `motion:`
// section; docs/simulator.md lists every key.
//
// The body frame B stands on the body's vertical axis at shoulder height and turns with the
// user's yaw: x to the user's left, y up, z forward (at yaw 0, B's axes are W's).

#include <Eigen/Core>
#include <vector>

#include "core/config.h"

namespace mimic::tools::simulate {

struct WaypointOptions {
  double t_s = 0.0;
  // The body axis point (origin of B) in W. y is the shoulder height relative to the start
  // (0 standing upright; W's origin is the interface's start position).
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  // The interface's look direction: yaw turns the torso (and the interface worn on it) about
  // the vertical, positive to the left; pitch tilts the interface about its x axis, positive
  // looking up; roll turns it about its optical axis. R_WI = R_y(yaw) R_x(-pitch) R_z(roll).
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  // The user comes to rest here (zero velocity); otherwise the path passes through smoothly.
  bool stop = true;
};

// The gait while walking: the body bobs vertically at the step frequency and sways sideways
// (and rolls) at half of it, once per stride, as the weight shifts from foot to foot. The
// amplitudes scale with speed as s^2 / (s^2 + s_half^2), s the horizontal body speed, so the
// gait fades in and out smoothly (its acceleration stays continuous) and vanishes at rest.
struct GaitOptions {
  double step_frequency_hz = 1.8;
  double bob_amplitude_m = 0.02;
  double sway_amplitude_m = 0.015;
  double roll_amplitude_rad = 0.026;  // 1.5 deg
  double half_amplitude_speed_mps = 0.25;
};

struct MotionOptions {
  // The interface in B: worn on the right shoulder, i.e. to the right (-x) of the body axis.
  Eigen::Vector3d p_BI_m{-0.2, 0.0, 0.0};
  GaitOptions gait;
  std::vector<WaypointOptions> waypoints;  // strictly increasing t_s, at least one
};

MotionOptions LoadMotionOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
