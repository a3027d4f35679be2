#pragma once
// Where the occluder of faults.occluder (occluder_options.h) is at each instant: its waypoints
// interpolated as the user's are (smooth_path.h: C3, minimum-snap between stops), standing on
// the floor. Geometry only; the textured box that is rendered is occluder.h.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <utility>

#include "tools/simulate/occluder_options.h"
#include "tools/simulate/smooth_path.h"

namespace mimic::tools::simulate {

// The occluder's frame O in W: its centre, turned by R_y(yaw).
struct OccluderPose {
  Eigen::Matrix3d R_WO = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WO_m = Eigen::Vector3d::Zero();
};

inline constexpr int kBoxCorners = 8;

// The corners of a box with its centre at center_W, turned by R_WB, of half extents half_m.
std::array<Eigen::Vector3d, kBoxCorners> BoxCorners_W(const Eigen::Vector3d& center_W, const Eigen::Matrix3d& R_WB,
                                                      const Eigen::Vector3d& half_m);

class OccluderPath {
 public:
  // `floor_y_m`: the room's floor, which the box stands on. options.enabled() must hold.
  OccluderPath(const OccluderOptions& options, double floor_y_m);

  // In the room from the first waypoint's time to the last's, both included.
  bool PresentAt(double t_s) const;
  // The pose at t (before the first waypoint and after the last, where it would stand).
  OccluderPose PoseAt(double t_s) const;
  const Eigen::Vector3d& half_extents_m() const { return half_m_; }
  // The box's corners at t, in W.
  std::array<Eigen::Vector3d, kBoxCorners> Corners_W(double t_s) const;
  // True when p_W lies inside the box grown by margin_m on every side, at t.
  bool Contains(const Eigen::Vector3d& p_W, double margin_m, double t_s) const;
  // The point where origin + t * direction first meets the box at t_s, in O (the point of
  // the box's surface, which moves with it), and that t > 0; nullopt when it misses or the
  // occluder is not in the room.
  std::optional<std::pair<double, Eigen::Vector3d>> CastRay(const Eigen::Vector3d& origin_W,
                                                            const Eigen::Vector3d& direction_W, double t_s) const;

  const OccluderOptions& options() const { return options_; }

 private:
  OccluderOptions options_;
  Eigen::Vector3d half_m_;
  double center_y_m_;
  SmoothPath x_, z_, yaw_;
};

}  // namespace mimic::tools::simulate
