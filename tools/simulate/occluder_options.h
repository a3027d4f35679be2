#pragma once
// A moving occluder, the scenario's `faults.occluder:` section (docs/simulator.md): a textured,
// person-sized box that walks through the room on a path of timed waypoints, between the user
// and the mapped walls. Its corners are real image corners on something that moves, which an
// estimator must keep out of its map; its pose over time goes into the dataset as ground truth
// (occluder_truth.h), so tests can tell which image points lie on it.
//
// The box's frame O: its centre, x across (the width, a person's shoulders), y up, z forward
// (its depth, the direction a person faces). It stands on the floor and turns about the
// vertical: R_WO = R_y(yaw). It is in the room only from its first waypoint's time to its
// last's (it comes in and goes out through a door); place those ends out of the camera's view
// if its coming and going should not be seen.

#include <Eigen/Core>
#include <vector>

#include "core/config.h"

namespace mimic::tools::simulate {

struct OccluderWaypointOptions {
  double t_s = 0.0;
  // The box's centre on the floor plane, in W.
  double x_m = 0.0;
  double z_m = 0.0;
  // O's z (the facing direction) turned from W's z about the vertical, positive to the left.
  double yaw_rad = 0.0;
  // Comes to rest here (zero velocity), or passes through smoothly (as motion.waypoints).
  bool stop = true;
};

struct OccluderOptions {
  // Width (O's x), height (y, from the floor up) and depth (z) [m]: a person's.
  Eigen::Vector3d size_m{0.5, 1.75, 0.3};
  // Strictly increasing times; empty: no occluder (the section is absent).
  std::vector<OccluderWaypointOptions> waypoints;

  bool enabled() const { return !waypoints.empty(); }
  double first_s() const { return waypoints.front().t_s; }
  double last_s() const { return waypoints.back().t_s; }
};

// Reads the `faults.occluder` section: `size_m` and at least one waypoint. Throws core::Error
// naming the file and key for an unknown key, a wrong type, a size out of range or waypoint
// times that do not increase. Where it walks (inside the room, clear of the boxes and of the
// user) is checked against the whole scenario (fault_checks.h).
OccluderOptions LoadOccluderOptions(const core::ConfigNode& node);

}  // namespace mimic::tools::simulate
