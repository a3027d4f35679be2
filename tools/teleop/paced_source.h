#pragma once
// Real-time replay (--realtime): a core::SensorSource that releases each sample of another at
// its own time, as if it arrived live. The first sample is released at once; sample k at
// (steady start) + (t_k - t_0) on the steady clock (robot/clock.h). The sample is pulled (an
// image decoded) before the wait, as a live camera delivers a decoded frame. A consumer that
// falls behind gets the late samples at once (a live queue); how late is recorded.
//
// A camera latency (camera_delay_s, docs/teleop.md "Command at send time") releases each frame
// that long after its stamp, as a camera whose frames arrive late: the samples behind it in
// time order wait for it (as the live merge holds them), but they count as received from their
// own due time on, and ReceivedAhead hands them out for the command prediction.

#include <atomic>
#include <deque>
#include <vector>

#include "core/sensor_stream.h"
#include "core/time.h"

namespace mimic::tools::teleop {

struct PacingOptions {
  // While waiting, the stop flag is looked at this often [s] (signals do not cut sleeps short).
  double stop_check_period_s = 0.005;
  // A frame is released this long after its stamp's due time [s] (a simulated camera latency).
  double camera_delay_s = 0.0;
};

class PacedSource final : public core::SensorSource {
 public:
  // `inner` must outlive this; `stop` (may be null) ends the wait and the stream.
  PacedSource(core::SensorSource* inner, const std::atomic<bool>* stop,
              const PacingOptions& options = {});

  // False at the end of `inner`, or when `stop` was set while waiting.
  bool Next(core::SensorSample* out) override;

  // The orientation and inertial samples due by now (received) but not yet released, stamped
  // from `from_ns` to `to_ns`, in time order (copies); reads ahead of the release as needed.
  void ReceivedAhead(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns, std::vector<core::SensorSample>* out);
  core::Timestamp_ns camera_delay_ns() const { return camera_delay_ns_; }
  // The dataset's time that the steady clock's `steady_ns` stands for, as paced.
  core::Timestamp_ns SensorNow(core::Timestamp_ns steady_ns) const {
    return first_sample_ns_ + (steady_ns - start_steady_ns_);
  }
  // steady = dataset time + this, as paced (0 before the first sample is released).
  core::Timestamp_ns steady_minus_sensor_ns() const {
    return start_steady_ns_ == 0 ? 0 : start_steady_ns_ - first_sample_ns_;
  }

  // Largest delay of a release behind its due time [ns] (the consumer was busy, or, with a
  // camera delay, a frame ahead of it held it).
  core::Timestamp_ns max_lateness_ns() const { return max_lateness_ns_; }
  std::int64_t released() const { return released_; }

 private:
  struct Pending {
    core::SensorSample sample;
    core::Timestamp_ns due_ns = 0;  // steady clock
  };
  // Pulls one more sample of `inner_` into pending_ (false at its end).
  bool ReadOne();

  core::SensorSource* inner_;
  const std::atomic<bool>* stop_;
  core::Timestamp_ns stop_check_period_ns_;
  core::Timestamp_ns camera_delay_ns_;
  std::deque<Pending> pending_;  // pulled, not yet released
  bool inner_ended_ = false;
  // The due time of the last sample read, by its stamp (without the camera delay).
  core::Timestamp_ns last_read_stamp_due_ns_ = 0;
  bool started_ = false;
  core::Timestamp_ns first_sample_ns_ = 0;  // dataset time of the first sample
  core::Timestamp_ns start_steady_ns_ = 0;  // steady clock when it was released
  core::Timestamp_ns max_lateness_ns_ = 0;
  std::int64_t released_ = 0;
};

}  // namespace mimic::tools::teleop
