#include "core/sensor_ranges.h"

#include <cmath>
#include <sstream>

#include "core/config.h"

namespace mimic::core {

namespace {

const char* const kAxes[] = {"x", "y", "z"};

std::string AxisProblem(const Eigen::Vector3d& v, double bound, const char* what,
                        const char* unit) {
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(v[i]) && std::abs(v[i]) <= bound) continue;
    std::ostringstream out;
    out << what << " " << kAxes[i] << " " << v[i] << " " << unit;
    if (std::isfinite(v[i])) {
      out << " is beyond the plausible ±" << bound << " " << unit;
    } else {
      out << " is not finite";
    }
    return out.str();
  }
  return "";
}

}  // namespace

SensorRanges LoadSensorRanges(const ConfigNode& node) {
  SensorRanges ranges;
  ranges.max_angular_rate_radps =
      node.GetDouble("max_angular_rate_radps", ranges.max_angular_rate_radps, Range::Positive());
  ranges.max_specific_force_mps2 =
      node.GetDouble("max_specific_force_mps2", ranges.max_specific_force_mps2, Range::Positive());
  return ranges;
}

std::string InertialSampleProblem(const InertialSample& sample, const SensorRanges& ranges) {
  const std::string rate =
      AxisProblem(sample.w_S_radps, ranges.max_angular_rate_radps, "angular rate", "rad/s");
  if (!rate.empty()) return rate;
  return AxisProblem(sample.f_S_mps2, ranges.max_specific_force_mps2, "specific force", "m/s^2");
}

}  // namespace mimic::core
