#pragma once
// Latency statistics over the most recent samples (a bounded window, so a long run neither
// grows without bound nor hides a recent slowdown behind hours of fast samples). The maximum
// and the count cover every sample since construction.

#include <cstdint>
#include <vector>

#include "core/time.h"

namespace mimic::robot {

struct LatencySummary {
  std::int64_t count = 0;  // samples since construction
  double mean_ms = 0.0;    // over the window; all zero when count == 0
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;  // since construction
};

// Not thread-safe: its owner guards it.
class LatencyRecorder {
 public:
  explicit LatencyRecorder(std::size_t window = kDefaultWindow);
  void Add(core::Timestamp_ns latency_ns);
  LatencySummary Summary() const;

  static constexpr std::size_t kDefaultWindow = 4096;

 private:
  std::size_t window_;
  std::vector<core::Timestamp_ns> samples_;  // a ring once full
  std::size_t next_ = 0;
  std::int64_t count_ = 0;
  core::Timestamp_ns max_ns_ = 0;
};

}  // namespace mimic::robot
