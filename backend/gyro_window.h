#pragma once
// The gyro's recent rates in the interface frame, kept for the exposure pose (exposure_pose.h):
// the rotation between a frame's exposure and its stamp is the gyro's, averaged over that
// interval, rather than the state's ω̂ extrapolated. Why: ω̂ follows the gyro with the motion
// model's large angular-acceleration noise, so it is about one gyro sample's noise (σ_ω) off at
// every instant, while the mean over the interval's samples is √n better; ∂h/∂t_d = H_q ω then
// carries the camera's real motion instead of ω̂'s noise, which at rest pulled t̂_d toward 0
// and let the orientation absorb the offset at the start of a motion (docs/filter.md).

#include <deque>
#include <optional>

#include <Eigen/Core>

#include "core/time.h"

namespace mimic::backend {

class GyroWindow {
 public:
  // Samples older than the newest minus `span_s` are dropped.
  explicit GyroWindow(double span_s);

  void Add(core::Timestamp_ns t_ns, const Eigen::Vector3d& w_I_radps);

  // The mean rate of the samples stamped in [t0_ns, t1_ns]; when none lies there, the sample
  // nearest to the interval; nullopt while no sample has been added.
  // `count`, when given, is set to the number of samples averaged (1 for the nearest).
  std::optional<Eigen::Vector3d> MeanRate(core::Timestamp_ns t0_ns, core::Timestamp_ns t1_ns,
                                          int* count = nullptr) const;

 private:
  struct Sample {
    core::Timestamp_ns t_ns = 0;
    Eigen::Vector3d w_I_radps = Eigen::Vector3d::Zero();
  };
  core::Timestamp_ns span_ns_ = 0;
  std::deque<Sample> samples_;  // by stamp
};

}  // namespace mimic::backend
