#include "tools/teleop/paced_source.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "robot/clock.h"

namespace mimic::tools::teleop {

PacedSource::PacedSource(core::SensorSource* inner, const std::atomic<bool>* stop,
                         const PacingOptions& options)
    : inner_(inner),
      stop_(stop),
      stop_check_period_ns_(core::SecondsToNanoseconds(options.stop_check_period_s)),
      camera_delay_ns_(core::SecondsToNanoseconds(options.camera_delay_s)) {
  CHECK(inner_ != nullptr);
  CHECK_GT(stop_check_period_ns_, 0);
  CHECK_GE(camera_delay_ns_, 0);
}

bool PacedSource::ReadOne() {
  if (inner_ended_) return false;
  Pending next;
  if (!inner_->Next(&next.sample)) {
    inner_ended_ = true;
    return false;
  }
  const core::Timestamp_ns t_ns = core::TimestampOf(next.sample);
  if (!started_) {
    // The first sample is released at once: the clocks are tied there.
    started_ = true;
    first_sample_ns_ = t_ns;
    start_steady_ns_ = robot::SteadyNow_ns();
  }
  const bool frame = std::holds_alternative<core::CameraFrame>(next.sample);
  last_read_stamp_due_ns_ = start_steady_ns_ + (t_ns - first_sample_ns_);
  next.due_ns = last_read_stamp_due_ns_ + (frame ? camera_delay_ns_ : 0);
  pending_.push_back(std::move(next));
  return true;
}

bool PacedSource::Next(core::SensorSample* out) {
  if (pending_.empty() && !ReadOne()) return false;
  const bool first = released_ == 0;
  const core::Timestamp_ns due_ns = pending_.front().due_ns;
  while (!first) {
    if (stop_ != nullptr && stop_->load()) return false;
    const core::Timestamp_ns now_ns = robot::SteadyNow_ns();
    if (now_ns >= due_ns) {
      max_lateness_ns_ = std::max(max_lateness_ns_, now_ns - due_ns);
      break;
    }
    const core::Timestamp_ns wait_ns = std::min(due_ns - now_ns, stop_check_period_ns_);
    std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  }
  *out = std::move(pending_.front().sample);
  pending_.pop_front();
  ++released_;
  return true;
}

void PacedSource::ReceivedAhead(core::Timestamp_ns from_ns, core::Timestamp_ns to_ns,
                                std::vector<core::SensorSample>* out) {
  const core::Timestamp_ns now_ns = robot::SteadyNow_ns();
  // Read on while the stream's time has not passed now: a delayed frame read ahead is not due
  // yet, but the samples behind it may be.
  while ((pending_.empty() || last_read_stamp_due_ns_ <= now_ns) && ReadOne()) {
  }
  for (const Pending& p : pending_) {
    if (p.due_ns > now_ns) continue;  // not received yet
    if (std::holds_alternative<core::CameraFrame>(p.sample)) continue;
    const core::Timestamp_ns t_ns = core::TimestampOf(p.sample);
    if (t_ns > to_ns) break;
    if (t_ns >= from_ns) out->push_back(p.sample);
  }
}

}  // namespace mimic::tools::teleop
