#include "backend/smoother/gyro_preintegration.h"

#include <glog/logging.h>

#include "backend/smoother/sample_interpolation.h"
#include "core/rotation.h"

namespace mimic::backend::smoother {

PreintegratedRotation PreintegrateGyro(const std::vector<RateSample>& samples,
                                       core::Timestamp_ns t_i_ns, core::Timestamp_ns t_j_ns,
                                       double sigma_gyro_radps) {
  CHECK(!samples.empty());
  CHECK_GT(t_j_ns, t_i_ns);
  CHECK_GT(sigma_gyro_radps, 0.0);
  const std::vector<core::Timestamp_ns> sample_t_ns = SampleTimes(samples);
  const std::vector<core::Timestamp_ns> knots = IntegrationKnots(sample_t_ns, t_i_ns, t_j_ns);

  auto rate_at = [&](core::Timestamp_ns t_ns) {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (const auto& [k, c] : SampleAt(sample_t_ns, t_ns)) w += c * samples[k].w_I_radps;
    return w;
  };
  std::vector<double> weight(samples.size(), 0.0);
  Eigen::Quaterniond dq_I = Eigen::Quaterniond::Identity();
  for (size_t m = 0; m + 1 < knots.size(); ++m) {
    const double h = core::NanosecondsToSeconds(knots[m + 1] - knots[m]);
    // ω is linear over the knot interval: its mean is the mean of its ends, and each end's
    // samples carry half of the interval (the trapezoid).
    const Eigen::Vector3d w_mean = 0.5 * (rate_at(knots[m]) + rate_at(knots[m + 1]));
    dq_I = dq_I * core::QuatFromRotationVector(w_mean * h);
    for (const core::Timestamp_ns t : {knots[m], knots[m + 1]}) {
      for (const auto& [k, c] : SampleAt(sample_t_ns, t)) weight[k] += c * h / 2.0;
    }
  }
  double sum_w2 = 0.0;
  for (const double w : weight) sum_w2 += w * w;

  PreintegratedRotation out;
  out.dt_s = core::NanosecondsToSeconds(t_j_ns - t_i_ns);
  out.dq_I = dq_I.normalized();
  out.covariance_rad2 = sigma_gyro_radps * sigma_gyro_radps * sum_w2 * Eigen::Matrix3d::Identity();
  return out;
}

}  // namespace mimic::backend::smoother
