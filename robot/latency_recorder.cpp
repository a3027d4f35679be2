#include "robot/latency_recorder.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mimic::robot {

namespace {
constexpr double kNanosecondsPerMillisecond = 1e6;
constexpr double kMedianQuantile = 0.5;
constexpr double kP99Quantile = 0.99;

double Ms(double ns) { return ns / kNanosecondsPerMillisecond; }

// The nearest-rank quantile of sorted samples.
core::Timestamp_ns Quantile(const std::vector<core::Timestamp_ns>& sorted, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}
}  // namespace

LatencyRecorder::LatencyRecorder(std::size_t window) : window_(std::max<std::size_t>(window, 1)) {
  samples_.reserve(window_);
}

void LatencyRecorder::Add(core::Timestamp_ns latency_ns) {
  if (samples_.size() < window_) {
    samples_.push_back(latency_ns);
  } else {
    samples_[next_] = latency_ns;
    next_ = (next_ + 1) % window_;
  }
  ++count_;
  max_ns_ = std::max(max_ns_, latency_ns);
}

LatencySummary LatencyRecorder::Summary() const {
  LatencySummary s;
  s.count = count_;
  if (samples_.empty()) return s;
  std::vector<core::Timestamp_ns> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const double sum = std::accumulate(sorted.begin(), sorted.end(), 0.0);
  s.mean_ms = Ms(sum / static_cast<double>(sorted.size()));
  s.p50_ms = Ms(static_cast<double>(Quantile(sorted, kMedianQuantile)));
  s.p99_ms = Ms(static_cast<double>(Quantile(sorted, kP99Quantile)));
  s.max_ms = Ms(static_cast<double>(max_ns_));
  return s;
}

}  // namespace mimic::robot
