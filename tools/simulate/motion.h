#pragma once
// The interface's motion over time: the waypoint paths (C3 polynomial splines), the walking gait
// and the shoulder mount combined analytically, so position, velocity, acceleration,
// orientation and angular velocity at any instant are exact and mutually consistent.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tools/simulate/motion_options.h"
#include "tools/simulate/pose.h"
#include "tools/simulate/smooth_path.h"

namespace mimic::tools::simulate {

// The interface frame I at an instant, in W.
struct InterfaceState {
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WI = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();    // d p_WI / dt
  Eigen::Vector3d a_W_mps2 = Eigen::Vector3d::Zero();   // d^2 p_WI / dt^2 (no gravity)
  Eigen::Vector3d w_W_radps = Eigen::Vector3d::Zero();  // dR_WI/dt = [w_W]x R_WI
};

class MotionModel {
 public:
  explicit MotionModel(const MotionOptions& options);

  InterfaceState StateAt(double t_s) const;
  Pose PoseAt(double t_s) const;
  // The gait amplitude factor in [0, 1) at t (0 at rest).
  double GaitEnvelope(double t_s) const;

  double last_waypoint_s() const { return options_.waypoints.back().t_s; }

 private:
  // The factor s^2 / (s^2 + s_half^2) and its first two time derivatives.
  PathSample Envelope(const PathSample& vx, const PathSample& vz) const;

  MotionOptions options_;
  SmoothPath x_, y_, z_, yaw_, pitch_, roll_;
};

}  // namespace mimic::tools::simulate
