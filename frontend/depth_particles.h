#pragma once
// Depth initialization of a new feature (Davison, MonoSLAM): a 1-D particle set over the depth
// lambda along the ray r + lambda h on which the feature was detected (r the camera centre,
// h the unit ray, both fixed at detection; lambda in metres along h).
//
// Prior: num_particles depths at the centres of equal cells of [min_depth_m, max_depth_m],
// equal weights. Each later frame the estimator projects r + lambda_i h for every particle
// (prediction h_i and innovation covariance S_i, from the backend), searches the union of
// their ellipses for the patch (frontend::SearchEllipses) and hands the match z here. The
// weights are multiplied by the Gaussian likelihood
//   p(z | lambda_i) = exp(-d_i^2 / 2) / (2 pi sqrt(det S_i)),  d_i^2 = (z - h_i)^T S_i^-1 (z - h_i)
// (in logarithms, so that no weight underflows), normalized, and particles below
// prune_weight_ratio / N are dropped (Davison prunes instead of resampling). A match farther
// than gate_sigma from every particle is inconsistent with the ray (a wrong match, a moving
// object) and is not applied. The feature is promoted when std/mean of the depth falls below
// max_std_over_mean, and abandoned when that has not happened after max_frames frames.
//
// The frontend knows nothing of poses: predictions come in as arrays aligned with depths_m().

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "frontend/frontend_options.h"
#include "frontend/predicted_measurement.h"

namespace mimic::frontend {

enum class DepthInitStatus { kInitializing, kPromoted, kAbandoned };
const char* ToString(DepthInitStatus status);

// What one frame did to the distribution.
enum class DepthUpdate { kApplied, kInconsistent, kNoMeasurement };
const char* ToString(DepthUpdate update);

struct DepthEstimate {
  double mean_m = 0.0;
  // Weighted variance of the particles plus cell_width^2 / 12, the variance of the uniform
  // cell each particle stands for (so that a collapse onto one particle still reports the
  // discretization's uncertainty).
  double variance_m2 = 0.0;
  double std_over_mean = 0.0;
  int num_particles = 0;
};

class DepthParticles {
 public:
  explicit DepthParticles(const DepthInitOptions& options);

  int num_particles() const { return static_cast<int>(depths_m_.size()); }
  const std::vector<double>& depths_m() const { return depths_m_; }
  std::vector<double> weights() const;  // normalized, aligned with depths_m()
  int frames() const { return frames_; }  // Update* calls so far
  int measurements_applied() const { return measurements_applied_; }
  DepthInitStatus status() const { return status_; }
  DepthEstimate Estimate() const;

  // One frame with a match at z_px. predictions[i] is that of depths_m()[i] (CHECKed size);
  // absent when that depth does not project (its particle then gets likelihood 0). CHECKs
  // that the feature is still initializing.
  DepthUpdate Update(const std::vector<std::optional<PredictedMeasurement>>& predictions,
                     const Eigen::Vector2d& z_px);
  // One frame without a match (failed or not tried): only the frame count advances.
  void UpdateWithoutMeasurement();

 private:
  void NormalizeAndPrune();
  void EndFrame(bool applied);

  DepthInitOptions options_;
  double cell_width_m_ = 0.0;
  std::vector<double> depths_m_;
  std::vector<double> log_weights_;  // normalized: log-sum-exp is 0
  int frames_ = 0;
  int measurements_applied_ = 0;
  DepthInitStatus status_ = DepthInitStatus::kInitializing;
};

}  // namespace mimic::frontend
