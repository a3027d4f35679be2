#include "backend/smoother/accel_preintegration.h"

#include <glog/logging.h>

#include "backend/smoother/sample_interpolation.h"

namespace mimic::backend::smoother {

PreintegratedAccel PreintegrateAccel(const std::vector<WorldAccelSample>& samples,
                                     core::Timestamp_ns t_i_ns, core::Timestamp_ns t_j_ns,
                                     double sigma_accel_mps2) {
  CHECK(!samples.empty());
  CHECK_GT(t_j_ns, t_i_ns);
  const std::vector<core::Timestamp_ns> sample_t_ns = SampleTimes(samples);
  const std::vector<core::Timestamp_ns> knots = IntegrationKnots(sample_t_ns, t_i_ns, t_j_ns);

  const double t_j_s = core::NanosecondsToSeconds(t_j_ns - t_i_ns);
  std::vector<double> w(samples.size(), 0.0), u(samples.size(), 0.0);
  for (size_t m = 0; m + 1 < knots.size(); ++m) {
    const double tau_s = core::NanosecondsToSeconds(knots[m] - t_i_ns);
    const double h = core::NanosecondsToSeconds(knots[m + 1] - knots[m]);
    const double D = t_j_s - tau_s;
    // With s linear from s_a to s_b over [τ, τ + h]: ∫ s = h (s_a + s_b)/2 and
    // ∫ (t_j − τ') s(τ') dτ' = h [s_a (D/2 − h/6) + s_b (D/2 − h/3)], D = t_j − τ.
    for (const auto& [k, c] : SampleAt(sample_t_ns, knots[m])) {
      w[k] += c * h / 2.0;
      u[k] += c * h * (D / 2.0 - h / 6.0);
    }
    for (const auto& [k, c] : SampleAt(sample_t_ns, knots[m + 1])) {
      w[k] += c * h / 2.0;
      u[k] += c * h * (D / 2.0 - h / 3.0);
    }
  }

  PreintegratedAccel out;
  out.dt_s = t_j_s;
  Eigen::Matrix2d weights = Eigen::Matrix2d::Zero();
  for (size_t k = 0; k < samples.size(); ++k) {
    out.dp_W_m += u[k] * samples[k].s_W_mps2;
    out.dv_W_mps += w[k] * samples[k].s_W_mps2;
    weights += Eigen::Vector2d(u[k], w[k]) * Eigen::RowVector2d(u[k], w[k]);
  }
  const double var = sigma_accel_mps2 * sigma_accel_mps2;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      out.covariance.block<3, 3>(3 * r, 3 * c) = var * weights(r, c) * Eigen::Matrix3d::Identity();
    }
  }
  return out;
}

}  // namespace mimic::backend::smoother
