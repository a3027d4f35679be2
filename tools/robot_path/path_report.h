#pragma once
// The robot's path against the user's (the paper's Fig. 10): the robot's logged path
// (mimic_robot_sim --state_csv, in WE) and the interface's path mapped into WE by the command
// policy's mapping (x^WE, y^WE) = (z^W, x^W) (robot/command_policy.h, MoveTargetOf), so both
// start at WE's origin and the robot should retrace the user's. Start and end positions, path
// lengths, how far the user's path strays from the robot's, and a PNG plot of them.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/trajectory.h"

namespace mimic::tools::robot_path {

using Path2 = std::vector<Eigen::Vector2d>;

// The interface's positions mapped into WE (MoveTargetOf).
Path2 UserPathInWE(const core::Trajectory& trajectory_WI);

struct PathSummary {
  Eigen::Vector2d start_WE_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_WE_m = Eigen::Vector2d::Zero();
  double end_from_start_m = 0.0;
  double length_m = 0.0;
};
// Throws core::Error when `path` is empty.
PathSummary Summarize(const Path2& path);

// For every point of `from`, the distance to the nearest point of `to` (polyline segments):
// the mean and the maximum. Both paths non-empty.
struct PathDeviation {
  double mean_m = 0.0;
  double max_m = 0.0;
};
PathDeviation DeviationOf(const Path2& from, const Path2& to);
// Distance from `p` to the polyline `path` (its nearest point).
double DistanceToPath(const Eigen::Vector2d& p, const Path2& path);

struct PathPlotStyle {
  int width_px = 900;
  int height_px = 900;
};
// Top-down plot in WE: x^WE up the page, y^WE to the left (the robot's left), equal scales; the
// robot's path, the user's true path (may be empty) and the user's estimated path, with their
// start and end marked. Throws core::Error naming `png_path` when it cannot be written.
void PlotPaths(const Path2& robot_WE, const Path2& user_truth_WE, const Path2& user_estimate_WE,
               const std::string& png_path, const PathPlotStyle& style = {});

}  // namespace mimic::tools::robot_path
