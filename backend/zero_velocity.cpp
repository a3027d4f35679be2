#include "backend/zero_velocity.h"

#include <limits>

#include "core/time.h"

namespace mimic::backend {

StationarityDetector::StationarityDetector(const ZeroVelocityOptions& options, double sigma_accel_mps2,
                                           double sigma_gyro_radps)
    : options_(options), sigma_accel_mps2_(sigma_accel_mps2), sigma_gyro_radps_(sigma_gyro_radps) {}

void StationarityDetector::Add(const core::InertialSample& sample) {
  window_.push_back(sample);
  const core::Timestamp_ns span_ns = core::SecondsToNanoseconds(options_.window_s);
  // Keep the newest sample that is at least window_s old, so the window spans window_s.
  while (window_.size() > 1 && sample.t_ns - window_[1].t_ns >= span_ns) window_.pop_front();
}

double StationarityDetector::Statistic() const {
  if (window_.size() < 2 ||
      window_.back().t_ns - window_.front().t_ns < core::SecondsToNanoseconds(options_.window_s)) {
    return std::numeric_limits<double>::infinity();
  }
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero();
  for (const core::InertialSample& s : window_) f_mean += s.f_S_mps2;
  f_mean /= static_cast<double>(window_.size());
  double sum = 0.0;
  for (const core::InertialSample& s : window_) {
    sum += (s.f_S_mps2 - f_mean).squaredNorm() / (sigma_accel_mps2_ * sigma_accel_mps2_) +
           s.w_S_radps.squaredNorm() / (sigma_gyro_radps_ * sigma_gyro_radps_);
  }
  return sum / static_cast<double>(window_.size());
}

void AppendZeroVelocityMeasurement(const EkfState& state, double sigma_mps, MeasurementStack* stack) {
  stack->Append(Eigen::Vector3d::Zero(), state.Value(state.v_W()),
                sigma_mps * sigma_mps * Eigen::Matrix3d::Identity(),
                {{&state.v_W(), Eigen::Matrix3d::Identity()}});
}

}  // namespace mimic::backend
