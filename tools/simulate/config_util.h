#pragma once
// Small conveniences for reading scenario keys through core::ConfigNode.

#include <Eigen/Core>
#include <string>

#include "core/config.h"

namespace mimic::tools::simulate {

inline constexpr double kRadiansPerDegree = M_PI / 180.0;

// A required or defaulted list of three numbers.
Eigen::Vector3d RequireVector3(const core::ConfigNode& node, const std::string& key,
                               core::Range range = {});
Eigen::Vector3d GetVector3(const core::ConfigNode& node, const std::string& key,
                           const Eigen::Vector3d& default_value, core::Range range = {});

// An angle written in degrees (key "..._deg"), returned in radians.
double GetDegreesAsRadians(const core::ConfigNode& node, const std::string& key,
                           double default_deg, core::Range range_deg = {});

}  // namespace mimic::tools::simulate
