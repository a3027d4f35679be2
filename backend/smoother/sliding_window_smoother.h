#pragma once
// The sliding-window smoother: each keyframe is added to the graph, the window is solved, and
// once it holds more than window_keyframes the oldest is settled (its estimate is final: every
// measurement that will ever touch it is in) and marginalized into the prior.

#include <deque>
#include <map>
#include <optional>

#include "backend/smoother/keyframe_input.h"
#include "backend/smoother/smoother_graph.h"
#include "backend/smoother/smoother_options.h"
#include "core/camera.h"

namespace mimic::backend::smoother {

// A keyframe leaving the window: what the filter said then, what the smoother settled on.
struct SettledKeyframe {
  KeyframeInput input;
  KeyframeEstimate estimate;
  // The smoother's points that the filter's map at this keyframe also held, id -> p_W (known
  // features excluded: both hold them fixed), among those the window's keyframes matched at
  // least consistency.min_feature_observations times.
  std::map<int, Eigen::Vector3d> shared_points;
  ResidualStatistics statistics;  // of the window just before settling
  double focal_scale = 1.0;       // the window's estimate of s (f = s f̂) just before settling
  std::optional<double> focal_scale_variance;  // ... and its variance (nullopt: s held, or none)
};

struct SolveStats {
  double solve_ms = 0.0;
  int iterations = 0;
  double final_cost = 0.0;
  bool converged = false;
  double covariance_ms = 0.0;  // the focal scale's variance, computed when a keyframe settles
  ResidualCounts residuals;    // the window's residual blocks by kind, at this solve
};

class SlidingWindowSmoother {
 public:
  // `camera` must outlive the smoother.
  SlidingWindowSmoother(const SmootherOptions& options, const core::CameraModel& camera);

  std::optional<SettledKeyframe> Add(const KeyframeInput& input);
  const SolveStats& last_solve() const { return last_solve_; }
  const SmootherGraph& graph() const { return graph_; }

 private:
  SmootherOptions options_;
  SmootherGraph graph_;
  std::deque<KeyframeInput> inputs_;  // parallel to the graph's keyframes
  SolveStats last_solve_;
};

}  // namespace mimic::backend::smoother
