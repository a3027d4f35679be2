#pragma once
// Small conveniences for reading scenario keys through core::ConfigNode.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/config.h"

namespace mimic::tools::simulate {

inline constexpr double kRadiansPerDegree = M_PI / 180.0;

// A required or defaulted list of three numbers.
Eigen::Vector3d RequireVector3(const core::ConfigNode& node, const std::string& key,
                               core::Range range = {});
Eigen::Vector3d GetVector3(const core::ConfigNode& node, const std::string& key,
                           const Eigen::Vector3d& default_value, core::Range range = {});

// An angle written in degrees (key "..._deg"), returned in radians.
double GetDegreesAsRadians(const core::ConfigNode& node, const std::string& key,
                           double default_deg, core::Range range_deg = {});

// The sequence `key` of timed waypoints (any struct with t_s: the user's, the occluder's),
// each read by load(node): at least one, with strictly increasing times.
template <typename Waypoint, typename Load>
std::vector<Waypoint> LoadTimedWaypoints(const core::ConfigNode& node, const std::string& key, Load load) {
  const std::vector<core::ConfigNode> nodes = node.Sequence(key);
  if (nodes.empty()) node.Fail(key, "needs at least one waypoint");
  std::vector<Waypoint> waypoints;
  for (const core::ConfigNode& w : nodes) {
    waypoints.push_back(load(w));
    if (waypoints.size() > 1 && !(waypoints.back().t_s > waypoints[waypoints.size() - 2].t_s)) {
      w.Fail("t_s", "waypoint times must increase strictly");
    }
  }
  return waypoints;
}

}  // namespace mimic::tools::simulate
