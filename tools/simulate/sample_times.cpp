#include "tools/simulate/sample_times.h"

#include <cmath>

namespace mimic::tools::simulate {

core::Timestamp_ns SampleTime_ns(long long k, double rate_hz) {
  return static_cast<core::Timestamp_ns>(
      std::llround(static_cast<double>(k) * core::kNanosecondsPerSecond / rate_hz));
}

std::vector<core::Timestamp_ns> SampleTimes_ns(double rate_hz, double duration_s) {
  const core::Timestamp_ns end_ns = core::SecondsToNanoseconds(duration_s);
  std::vector<core::Timestamp_ns> times;
  for (long long k = 0;; ++k) {
    const core::Timestamp_ns t = SampleTime_ns(k, rate_hz);
    if (t > end_ns) break;
    times.push_back(t);
  }
  return times;
}

}  // namespace mimic::tools::simulate
