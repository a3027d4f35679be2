#pragma once
// A clock that stands still until the test advances it, for the robot layer's timeouts and
// periods (robot/clock.h): a test moves time to just before and just after a deadline and
// checks what the code did at each, instead of timing the code against wall-clock windows.
// The threads that read it keep running on their own; a test waits (bounded, wait_helpers.h)
// for evidence that they have seen the new time before it asserts.

#include <atomic>

#include "core/time.h"
#include "robot/clock.h"

namespace mimic::test {

class ManualClock final : public robot::Clock {
 public:
  // Starts far from 0, as a steady clock does, so "0 = never" stays distinguishable.
  static constexpr core::Timestamp_ns kStart_ns = 1000 * core::Timestamp_ns{1000000000};

  core::Timestamp_ns Now_ns() const override { return now_ns_.load(); }
  void Advance(double dt_s) { now_ns_.fetch_add(core::SecondsToNanoseconds(dt_s)); }

 private:
  std::atomic<core::Timestamp_ns> now_ns_{kStart_ns};
};

}  // namespace mimic::test
