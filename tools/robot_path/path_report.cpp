#include "tools/robot_path/path_report.h"

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "robot/command_policy.h"
#include "tools/eval/plot_canvas.h"

namespace mimic::tools::robot_path {

Path2 UserPathInWE(const core::Trajectory& trajectory_WI) {
  Path2 path;
  path.reserve(trajectory_WI.size());
  for (const core::StampedPose& pose : trajectory_WI) path.push_back(robot::MoveTargetOf(pose.p_RB));
  return path;
}

PathSummary Summarize(const Path2& path) {
  if (path.empty()) throw core::Error("an empty path has no start or end");
  PathSummary s;
  s.start_WE_m = path.front();
  s.end_WE_m = path.back();
  s.end_from_start_m = (s.end_WE_m - s.start_WE_m).norm();
  for (std::size_t i = 1; i < path.size(); ++i) s.length_m += (path[i] - path[i - 1]).norm();
  return s;
}

double DistanceToPath(const Eigen::Vector2d& p, const Path2& path) {
  if (path.size() == 1) return (p - path.front()).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i - 1];
    const Eigen::Vector2d ab = path[i] - a;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

PathDeviation DeviationOf(const Path2& from, const Path2& to) {
  if (from.empty() || to.empty()) throw core::Error("path deviation needs two non-empty paths");
  PathDeviation d;
  for (const Eigen::Vector2d& p : from) {
    const double distance = DistanceToPath(p, to);
    d.mean_m += distance;
    d.max_m = std::max(d.max_m, distance);
  }
  d.mean_m /= static_cast<double>(from.size());
  return d;
}

namespace {

// Plot coordinates: horizontal = -y^WE (so the robot's left is drawn left, the tick labels
// showing y^WE), vertical = x^WE.
void Split(const Path2& path, std::vector<double>* h, std::vector<double>* v) {
  for (const Eigen::Vector2d& p : path) {
    h->push_back(-p.y());
    v->push_back(p.x());
  }
}

void AddPath(const Path2& path, const cv::Scalar& bgr, const std::string& name, eval::Plot* plot) {
  if (path.empty()) return;
  std::vector<double> h, v;
  Split(path, &h, &v);
  plot->AddLine(h, v, bgr, name);
  plot->AddLabeledMarkers({h.front(), h.back()}, {v.front(), v.back()}, {"start", "end"}, bgr, "");
}

}  // namespace

void PlotPaths(const Path2& robot_WE, const Path2& user_truth_WE, const Path2& user_estimate_WE,
               const std::string& png_path, const PathPlotStyle& style) {
  eval::PlotStyle plot_style;
  plot_style.width_px = style.width_px;
  plot_style.height_px = style.height_px;
  eval::Plot plot("The robot's path against the user's (in WE; cf. the paper's Fig. 10)",
                  "y^WE [m] (robot's left <-)", "x^WE [m] (forward)", plot_style);
  plot.SetEqualAspect();
  plot.SetXTickSign(-1.0);
  AddPath(user_truth_WE, eval::plot_colors::kReference, "user (truth), mapped (z^W, x^W)", &plot);
  AddPath(user_estimate_WE, eval::plot_colors::kEstimate, "user (estimate), mapped", &plot);
  AddPath(robot_WE, eval::plot_colors::kMarker, "robot (mimic_robot_sim state log)", &plot);
  plot.Save(png_path);
}

}  // namespace mimic::tools::robot_path
