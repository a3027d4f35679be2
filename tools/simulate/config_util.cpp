#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {
constexpr int kVector3Size = 3;
}  // namespace

Eigen::Vector3d RequireVector3(const core::ConfigNode& node, const std::string& key,
                               core::Range range) {
  return node.RequireVector(key, kVector3Size, range);
}

Eigen::Vector3d GetVector3(const core::ConfigNode& node, const std::string& key,
                           const Eigen::Vector3d& default_value, core::Range range) {
  return node.GetVector(key, default_value, range);
}

double GetDegreesAsRadians(const core::ConfigNode& node, const std::string& key,
                           double default_deg, core::Range range_deg) {
  return node.GetDouble(key, default_deg, range_deg) * kRadiansPerDegree;
}

}  // namespace mimic::tools::simulate
