// The inertial line parser (tools/common/inertial_line.h), each line of the input, and the
// plausibility check a live source applies after it.

#include "core/sensor_ranges.h"
#include "tests/fuzz/fuzz_input.h"
#include "tools/common/inertial_line.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mimic;
  constexpr double kQuaternionNormTolerance = 0.01;
  std::string_view text = fuzz::AsText(data, size);
  while (true) {
    const std::size_t newline = text.find('\n');
    tools::ParsedInertialLine parsed;
    std::string error;
    if (tools::ParseInertialLine(text.substr(0, newline), kQuaternionNormTolerance, &parsed, &error) &&
        parsed.kind == tools::ParsedInertialLine::Kind::kInertial) {
      core::InertialSampleProblem(parsed.inertial, core::SensorRanges{});
    }
    if (newline == std::string_view::npos) break;
    text.remove_prefix(newline + 1);
  }
  return 0;
}
