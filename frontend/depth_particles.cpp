#include "frontend/depth_particles.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "frontend/search_region.h"

namespace mimic::frontend {

namespace {

constexpr double kLogTwoPi = 1.8378770664093453;  // log(2 pi), the 2-D Gaussian's constant
constexpr double kUniformCellVarianceFactor = 1.0 / 12.0;  // variance of U(0, 1)
constexpr double kNegativeInfinity = -std::numeric_limits<double>::infinity();

}  // namespace

const char* ToString(DepthInitStatus status) {
  switch (status) {
    case DepthInitStatus::kInitializing:
      return "initializing";
    case DepthInitStatus::kPromoted:
      return "promoted";
    case DepthInitStatus::kAbandoned:
      return "abandoned";
  }
  return "unknown";
}

const char* ToString(DepthUpdate update) {
  switch (update) {
    case DepthUpdate::kApplied:
      return "applied";
    case DepthUpdate::kInconsistent:
      return "inconsistent";
    case DepthUpdate::kNoMeasurement:
      return "no-measurement";
  }
  return "unknown";
}

DepthParticles::DepthParticles(const DepthInitOptions& options) : options_(options) {
  CHECK_GE(options.num_particles, 1);
  CHECK_GT(options.max_depth_m, options.min_depth_m);
  const int n = options.num_particles;
  cell_width_m_ = (options.max_depth_m - options.min_depth_m) / n;
  depths_m_.resize(n);
  for (int i = 0; i < n; ++i) depths_m_[i] = options.min_depth_m + (i + 0.5) * cell_width_m_;
  log_weights_.assign(n, -std::log(static_cast<double>(n)));
}

std::vector<double> DepthParticles::weights() const {
  std::vector<double> w(log_weights_.size());
  std::transform(log_weights_.begin(), log_weights_.end(), w.begin(), [](double lw) { return std::exp(lw); });
  return w;
}

DepthEstimate DepthParticles::Estimate() const {
  DepthEstimate e;
  e.num_particles = num_particles();
  const std::vector<double> w = weights();
  for (size_t i = 0; i < w.size(); ++i) e.mean_m += w[i] * depths_m_[i];
  double spread_m2 = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    const double d = depths_m_[i] - e.mean_m;
    spread_m2 += w[i] * d * d;
  }
  e.variance_m2 = spread_m2 + kUniformCellVarianceFactor * cell_width_m_ * cell_width_m_;
  e.std_over_mean = std::sqrt(e.variance_m2) / e.mean_m;
  return e;
}

DepthUpdate DepthParticles::Update(const std::vector<std::optional<PredictedMeasurement>>& predictions,
                                   const Eigen::Vector2d& z_px) {
  CHECK(status_ == DepthInitStatus::kInitializing) << "depth particles already " << ToString(status_);
  CHECK_EQ(predictions.size(), depths_m_.size()) << "one prediction per particle";
  const double gate2 = options_.gate_sigma * options_.gate_sigma;
  std::vector<double> log_likelihood(depths_m_.size(), kNegativeInfinity);
  bool consistent = false;
  for (size_t i = 0; i < predictions.size(); ++i) {
    const std::optional<PredictedMeasurement>& p = predictions[i];
    if (!p || !p->h_px.allFinite() || !IsValidInnovationCovariance(p->S_px2)) continue;
    const double d2 = MahalanobisSquared(*p, z_px);
    consistent = consistent || d2 <= gate2;
    log_likelihood[i] = -0.5 * d2 - kLogTwoPi - 0.5 * std::log(p->S_px2.determinant());
  }
  if (!consistent) {
    EndFrame(false);
    return DepthUpdate::kInconsistent;
  }
  for (size_t i = 0; i < log_weights_.size(); ++i) log_weights_[i] += log_likelihood[i];
  NormalizeAndPrune();
  ++measurements_applied_;
  EndFrame(true);
  return DepthUpdate::kApplied;
}

void DepthParticles::UpdateWithoutMeasurement() {
  CHECK(status_ == DepthInitStatus::kInitializing) << "depth particles already " << ToString(status_);
  EndFrame(false);
}

void DepthParticles::NormalizeAndPrune() {
  // Log-sum-exp normalization; at least one particle is finite (the gate passed for it).
  for (int pass = 0; pass < 2; ++pass) {
    const double max_lw = *std::max_element(log_weights_.begin(), log_weights_.end());
    double sum = 0.0;
    for (double lw : log_weights_) sum += std::exp(lw - max_lw);
    const double log_total = max_lw + std::log(sum);
    for (double& lw : log_weights_) lw -= log_total;
    if (pass == 1) break;
    // Prune once, then renormalize (the second pass).
    const double log_threshold = std::log(options_.prune_weight_ratio / num_particles());
    size_t kept = 0;
    for (size_t i = 0; i < log_weights_.size(); ++i) {
      if (log_weights_[i] < log_threshold) continue;
      depths_m_[kept] = depths_m_[i];
      log_weights_[kept] = log_weights_[i];
      ++kept;
    }
    depths_m_.resize(kept);
    log_weights_.resize(kept);
  }
}

void DepthParticles::EndFrame(bool applied) {
  ++frames_;
  if (applied && Estimate().std_over_mean < options_.max_std_over_mean) {
    status_ = DepthInitStatus::kPromoted;
    return;
  }
  if (frames_ >= options_.max_frames) status_ = DepthInitStatus::kAbandoned;
}

}  // namespace mimic::frontend
