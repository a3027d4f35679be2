#pragma once
// Time: int64 nanoseconds in files and sample types; seconds (double) only inside the math.

#include <cstdint>

namespace mimic::core {

using Timestamp_ns = std::int64_t;

inline constexpr double kNanosecondsPerSecond = 1e9;

inline double NanosecondsToSeconds(Timestamp_ns t_ns) {
  return static_cast<double>(t_ns) / kNanosecondsPerSecond;
}

// Rounds to the nearest nanosecond, so that a period of 1/30 s does not drift by truncation.
Timestamp_ns SecondsToNanoseconds(double t_s);

}  // namespace mimic::core
