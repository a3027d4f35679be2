#pragma once
// Timestamps of the simulated streams: integer nanoseconds from 0, sample k of a stream at
// rate r at round(k * 1e9 / r), so that a 30 Hz camera does not drift by truncation.

#include <vector>

#include "core/time.h"

namespace mimic::tools::simulate {

core::Timestamp_ns SampleTime_ns(long long k, double rate_hz);

// Every sample time from 0 up to and including duration_s.
std::vector<core::Timestamp_ns> SampleTimes_ns(double rate_hz, double duration_s);

}  // namespace mimic::tools::simulate
