#include "core/samples.h"

namespace mimic::core {

Timestamp_ns TimestampOf(const SensorSample& sample) {
  return std::visit([](const auto& s) { return s.t_ns; }, sample);
}

}  // namespace mimic::core
