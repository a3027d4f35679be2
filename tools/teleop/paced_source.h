#pragma once
// Real-time replay (--realtime): a core::SensorSource that releases each sample of another at
// its own time, as if it arrived live. The first sample is released at once; sample k at
// (steady start) + (t_k - t_0) on the steady clock (robot/clock.h). The sample is pulled (an
// image decoded) before the wait, as a live camera delivers a decoded frame. A consumer that
// falls behind gets the late samples at once (a live queue); how late is recorded.

#include <atomic>

#include "core/sensor_stream.h"
#include "core/time.h"

namespace mimic::tools::teleop {

struct PacingOptions {
  // While waiting, the stop flag is looked at this often [s] (signals do not cut sleeps short).
  double stop_check_period_s = 0.005;
};

class PacedSource final : public core::SensorSource {
 public:
  // `inner` must outlive this; `stop` (may be null) ends the wait and the stream.
  PacedSource(core::SensorSource* inner, const std::atomic<bool>* stop,
              const PacingOptions& options = {});

  // False at the end of `inner`, or when `stop` was set while waiting.
  bool Next(core::SensorSample* out) override;

  // Largest delay of a release behind its due time [ns] (the consumer was busy).
  core::Timestamp_ns max_lateness_ns() const { return max_lateness_ns_; }
  std::int64_t released() const { return released_; }

 private:
  core::SensorSource* inner_;
  const std::atomic<bool>* stop_;
  core::Timestamp_ns stop_check_period_ns_;
  bool started_ = false;
  core::Timestamp_ns first_sample_ns_ = 0;  // dataset time of the first sample
  core::Timestamp_ns start_steady_ns_ = 0;  // steady clock when it was released
  core::Timestamp_ns max_lateness_ns_ = 0;
  std::int64_t released_ = 0;
};

}  // namespace mimic::tools::teleop
