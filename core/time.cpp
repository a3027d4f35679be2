#include "core/time.h"

#include <cmath>

namespace mimic::core {

Timestamp_ns SecondsToNanoseconds(double t_s) {
  return static_cast<Timestamp_ns>(std::llround(t_s * kNanosecondsPerSecond));
}

}  // namespace mimic::core
