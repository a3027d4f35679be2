#pragma once
// Ground truth in EuRoC's state_groundtruth_estimate0 format. The "body" of mimic's simulated
// datasets is the interface frame I (the camera; cam0's T_BS is the identity), so each row is
// the pose of I in W, its velocity in W, and the IMU's biases (in S, as imu0 carries them).

#include <vector>

#include "core/trajectory.h"
#include "tools/simulate/inertial_sensor.h"
#include "tools/simulate/motion.h"

namespace mimic::tools::simulate {

core::EurocGroundTruthSample GroundTruthAt(const MotionModel& motion, const std::vector<ImuBias>& biases,
                                           core::Timestamp_ns t_ns);

// Rows from t = 0 to duration_s at rate_hz.
std::vector<core::EurocGroundTruthSample> SimulateGroundTruth(const MotionModel& motion,
                                                              const std::vector<ImuBias>& biases,
                                                              double rate_hz, double duration_s);

}  // namespace mimic::tools::simulate
