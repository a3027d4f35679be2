#include "tools/common/stop_signal.h"

#include <signal.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "core/time.h"
#include "robot/clock.h"

namespace mimic::tools {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

void OnSignal(int signal) {
  g_signal.store(signal);
  g_stop.store(true);
}

// How often WaitForStop looks at the flag and the clock.
constexpr auto kWaitPeriod = std::chrono::milliseconds(20);

}  // namespace

void InstallStopSignalHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>* StopFlag() { return &g_stop; }

int StopSignal() { return g_signal.load(); }

void WaitForStop(double duration_s) {
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  const core::Timestamp_ns duration_ns = core::SecondsToNanoseconds(duration_s);
  while (!g_stop.load()) {
    if (duration_ns > 0 && robot::SteadyNow_ns() - start_ns >= duration_ns) return;
    std::this_thread::sleep_for(kWaitPeriod);
  }
}

}  // namespace mimic::tools
