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
      stop_check_period_ns_(core::SecondsToNanoseconds(options.stop_check_period_s)) {
  CHECK(inner_ != nullptr);
  CHECK_GT(stop_check_period_ns_, 0);
}

bool PacedSource::Next(core::SensorSample* out) {
  if (!inner_->Next(out)) return false;
  const core::Timestamp_ns t_ns = core::TimestampOf(*out);
  if (!started_) {
    started_ = true;
    first_sample_ns_ = t_ns;
    start_steady_ns_ = robot::SteadyNow_ns();
    ++released_;
    return true;
  }
  const core::Timestamp_ns due_ns = start_steady_ns_ + (t_ns - first_sample_ns_);
  while (true) {
    if (stop_ != nullptr && stop_->load()) return false;
    const core::Timestamp_ns now_ns = robot::SteadyNow_ns();
    if (now_ns >= due_ns) {
      max_lateness_ns_ = std::max(max_lateness_ns_, now_ns - due_ns);
      break;
    }
    const core::Timestamp_ns wait_ns = std::min(due_ns - now_ns, stop_check_period_ns_);
    std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
  }
  ++released_;
  return true;
}

}  // namespace mimic::tools::teleop
