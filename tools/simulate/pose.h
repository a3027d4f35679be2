#pragma once
// The pose of the interface frame I in the world W at an instant, as the renderer needs it.

#include <Eigen/Core>
#include <functional>

namespace mimic::tools::simulate {

struct Pose {
  Eigen::Matrix3d R_WI = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WI_m = Eigen::Vector3d::Zero();
};

// The pose at time t (seconds since the start of the simulation).
using PoseFunction = std::function<Pose(double t_s)>;

}  // namespace mimic::tools::simulate
