#pragma once
// The physically plausible range of the inertial readings (config section `sensor_ranges:`,
// configs/paper.yaml). A reading beyond it is not a measurement but a corrupt one: a finite
// 1e10 m/s^2 drove the position to 1e9 m with no frame marked unhealthy, and 1e300 overflowed
// into a CHECK in the estimator (issue 23). The readers refuse it where it enters: a dataset's
// imu0/data.csv with an error naming the file and line, a live stream by dropping and counting
// the line.

#include <string>

#include "core/samples.h"

namespace mimic::core {

class ConfigNode;

struct SensorRanges {
  // |each axis| of the angular rate [rad/s]: 35 rad/s is 2000 deg/s, the largest full scale
  // of common MEMS gyroscopes.
  double max_angular_rate_radps = 35.0;
  // |each axis| of the specific force [m/s^2]: 160 m/s^2 is 16 g, the largest full scale of
  // common MEMS accelerometers for motion sensing.
  double max_specific_force_mps2 = 160.0;
};

// Throws core::Error naming the key when a bound is not a positive finite number.
SensorRanges LoadSensorRanges(const ConfigNode& node);

// "" when every value of `sample` is finite and within `ranges`; otherwise which value is
// not, with its unit ("angular rate x 1e+300 rad/s is beyond the plausible ±35 rad/s").
std::string InertialSampleProblem(const InertialSample& sample, const SensorRanges& ranges);

}  // namespace mimic::core
