#include "backend/smoother/sliding_window_smoother.h"

#include <chrono>
#include <utility>

namespace mimic::backend::smoother {
namespace {
constexpr double kMillisecondsPerSecond = 1e3;
}  // namespace

SlidingWindowSmoother::SlidingWindowSmoother(const SmootherOptions& options,
                                             const core::CameraModel& camera)
    : options_(options), graph_(options, camera) {}

std::optional<SettledKeyframe> SlidingWindowSmoother::Add(const KeyframeInput& input) {
  graph_.AddKeyframe(input);
  inputs_.push_back(input);
  const ceres::Solver::Summary summary = graph_.Solve(options_.solver);
  last_solve_.solve_ms = summary.total_time_in_seconds * kMillisecondsPerSecond;
  last_solve_.iterations = static_cast<int>(summary.iterations.size());
  last_solve_.final_cost = summary.final_cost;
  last_solve_.converged = summary.termination_type == ceres::CONVERGENCE;
  last_solve_.covariance_ms = 0.0;
  last_solve_.residuals = graph_.CountResiduals();
  if (graph_.num_keyframes() <= options_.window_keyframes) return std::nullopt;

  SettledKeyframe settled;
  settled.input = std::move(inputs_.front());
  inputs_.pop_front();
  settled.estimate = graph_.Keyframe(0);
  settled.statistics = graph_.Statistics();
  settled.focal_scale = graph_.focal_scale();
  const auto covariance_start = std::chrono::steady_clock::now();
  settled.focal_scale_variance = graph_.FocalScaleVariance();
  last_solve_.covariance_ms = std::chrono::duration<double, std::milli>(
                                  std::chrono::steady_clock::now() - covariance_start)
                                  .count();
  const std::map<int, Eigen::Vector3d> points = graph_.Points();
  for (const PointEstimate& p : settled.input.points) {
    if (p.known) continue;
    const auto it = points.find(p.id);
    // Only points the window constrains well enough to be a reference: with fewer views the
    // smoother's depth is barely better determined than the filter's.
    if (it != points.end() &&
        graph_.ObservationCount(p.id) >= options_.consistency.min_feature_observations) {
      settled.shared_points[p.id] = it->second;
    }
  }
  graph_.MarginalizeOldest();
  return settled;
}

}  // namespace mimic::backend::smoother
