#pragma once
// Bounded waiting for the robot layer's threaded and networked tests: every wait has a limit,
// so a broken peer fails a test instead of hanging it.

#include <sys/resource.h>

#include <chrono>
#include <thread>

#include "core/time.h"
#include "robot/clock.h"

namespace mimic::test {

// Every wait in these tests is bounded by this.
inline constexpr double kMaxWait_s = 3.0;
// How often WaitFor looks again.
inline constexpr std::chrono::milliseconds kPollPeriod{1};

inline double SecondsSince(core::Timestamp_ns start_ns) {
  return core::NanosecondsToSeconds(robot::SteadyNow_ns() - start_ns);
}

// Polls `done` for at most `max_s`; true when it came true.
template <typename Done>
bool WaitFor(Done done, double max_s = kMaxWait_s) {
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  while (!done()) {
    if (SecondsSince(start_ns) > max_s) return false;
    std::this_thread::sleep_for(kPollPeriod);
  }
  return true;
}

// Times the calling thread gave up the CPU by itself (waiting on a lock, a blocking system
// call, a sleep). Preemption by other processes is counted apart by the kernel (ru_nivcsw),
// so this counts blocking and nothing else.
inline long VoluntaryContextSwitches() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_nvcsw;
}

}  // namespace mimic::test
