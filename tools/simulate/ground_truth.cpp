#include "tools/simulate/ground_truth.h"

#include "tools/simulate/sample_times.h"

namespace mimic::tools::simulate {

core::EurocGroundTruthSample GroundTruthAt(const MotionModel& motion, const std::vector<ImuBias>& biases,
                                           core::Timestamp_ns t_ns) {
  const InterfaceState state = motion.StateAt(core::NanosecondsToSeconds(t_ns));
  const ImuBias bias = BiasAt(biases, t_ns);
  core::EurocGroundTruthSample g;
  g.pose.t_ns = t_ns;
  g.pose.p_RB = state.p_WI_m;
  g.pose.q_RB = Eigen::Quaterniond(state.R_WI).normalized();
  g.v_RB_mps = state.v_W_mps;
  g.gyro_bias_radps = bias.gyro_S_radps;
  g.accel_bias_mps2 = bias.accel_S_mps2;
  return g;
}

std::vector<core::EurocGroundTruthSample> SimulateGroundTruth(const MotionModel& motion,
                                                              const std::vector<ImuBias>& biases,
                                                              double rate_hz, double duration_s) {
  std::vector<core::EurocGroundTruthSample> rows;
  for (const core::Timestamp_ns t_ns : SampleTimes_ns(rate_hz, duration_s)) {
    rows.push_back(GroundTruthAt(motion, biases, t_ns));
  }
  return rows;
}

}  // namespace mimic::tools::simulate
