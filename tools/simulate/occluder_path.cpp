#include "tools/simulate/occluder_path.h"

#include <Eigen/Geometry>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mimic::tools::simulate {

namespace {

constexpr double kHalf = 0.5;
constexpr int kAxes = 3;

const std::vector<OccluderWaypointOptions>& CheckedWaypoints(const OccluderOptions& options) {
  CHECK(options.enabled()) << "an occluder needs waypoints";
  return options.waypoints;
}

}  // namespace

OccluderPath::OccluderPath(const OccluderOptions& options, double floor_y_m)
    : options_(options),
      half_m_(kHalf * options.size_m),
      center_y_m_(floor_y_m + kHalf * options.size_m.y()),
      x_(PathThroughWaypoints(CheckedWaypoints(options), &OccluderWaypointOptions::x_m)),
      z_(PathThroughWaypoints(options.waypoints, &OccluderWaypointOptions::z_m)),
      yaw_(PathThroughWaypoints(options.waypoints, &OccluderWaypointOptions::yaw_rad)) {}

bool OccluderPath::PresentAt(double t_s) const { return t_s >= options_.first_s() && t_s <= options_.last_s(); }

OccluderPose OccluderPath::PoseAt(double t_s) const {
  OccluderPose pose;
  pose.R_WO = Eigen::AngleAxisd(yaw_.Evaluate(t_s).value, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.p_WO_m = Eigen::Vector3d(x_.Evaluate(t_s).value, center_y_m_, z_.Evaluate(t_s).value);
  return pose;
}

std::array<Eigen::Vector3d, kBoxCorners> BoxCorners_W(const Eigen::Vector3d& center_W, const Eigen::Matrix3d& R_WB,
                                                      const Eigen::Vector3d& half_m) {
  std::array<Eigen::Vector3d, kBoxCorners> corners;
  for (int i = 0; i < kBoxCorners; ++i) {
    // Bit a of i picks the max (1) or min (0) side of axis a.
    const Eigen::Vector3d sign((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    corners[i] = center_W + R_WB * sign.cwiseProduct(half_m);
  }
  return corners;
}

std::array<Eigen::Vector3d, kBoxCorners> OccluderPath::Corners_W(double t_s) const {
  const OccluderPose pose = PoseAt(t_s);
  return BoxCorners_W(pose.p_WO_m, pose.R_WO, half_m_);
}

bool OccluderPath::Contains(const Eigen::Vector3d& p_W, double margin_m, double t_s) const {
  const OccluderPose pose = PoseAt(t_s);
  const Eigen::Vector3d p_O = pose.R_WO.transpose() * (p_W - pose.p_WO_m);
  return (p_O.cwiseAbs().array() < (half_m_.array() + margin_m)).all();
}

std::optional<std::pair<double, Eigen::Vector3d>> OccluderPath::CastRay(const Eigen::Vector3d& origin_W,
                                                                        const Eigen::Vector3d& direction_W,
                                                                        double t_s) const {
  if (!PresentAt(t_s)) return std::nullopt;
  const OccluderPose pose = PoseAt(t_s);
  const Eigen::Vector3d o_O = pose.R_WO.transpose() * (origin_W - pose.p_WO_m);
  const Eigen::Vector3d d_O = pose.R_WO.transpose() * direction_W;
  // The slab method.
  double t_near = -std::numeric_limits<double>::infinity(), t_far = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < kAxes; ++axis) {
    if (d_O[axis] == 0.0) {
      if (std::abs(o_O[axis]) > half_m_[axis]) return std::nullopt;
      continue;
    }
    const double t1 = (-half_m_[axis] - o_O[axis]) / d_O[axis];
    const double t2 = (half_m_[axis] - o_O[axis]) / d_O[axis];
    t_near = std::max(t_near, std::min(t1, t2));
    t_far = std::min(t_far, std::max(t1, t2));
  }
  if (!(t_near <= t_far && t_near > 0.0)) return std::nullopt;
  return std::make_pair(t_near, Eigen::Vector3d(o_O + t_near * d_O));
}

}  // namespace mimic::tools::simulate
