#include "backend/gyro_window.h"

#include <cstdlib>

namespace mimic::backend {

GyroWindow::GyroWindow(double span_s) : span_ns_(core::SecondsToNanoseconds(span_s)) {}

void GyroWindow::Add(core::Timestamp_ns t_ns, const Eigen::Vector3d& w_I_radps) {
  if (!samples_.empty() && t_ns < samples_.back().t_ns) return;  // out of order: not a rate of now
  samples_.push_back({t_ns, w_I_radps});
  while (!samples_.empty() && samples_.front().t_ns < t_ns - span_ns_) samples_.pop_front();
}

std::optional<Eigen::Vector3d> GyroWindow::MeanRate(core::Timestamp_ns t0_ns,
                                                    core::Timestamp_ns t1_ns, int* count) const {
  if (samples_.empty()) return std::nullopt;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  const Sample* nearest = &samples_.front();
  core::Timestamp_ns nearest_gap_ns = -1;
  for (const Sample& s : samples_) {
    if (s.t_ns >= t0_ns && s.t_ns <= t1_ns) {
      sum += s.w_I_radps;
      ++n;
    }
    const core::Timestamp_ns gap_ns = s.t_ns < t0_ns ? t0_ns - s.t_ns : (s.t_ns > t1_ns ? s.t_ns - t1_ns : 0);
    if (nearest_gap_ns < 0 || gap_ns < nearest_gap_ns) {
      nearest_gap_ns = gap_ns;
      nearest = &s;
    }
  }
  if (count != nullptr) *count = n == 0 ? 1 : n;
  if (n == 0) return nearest->w_I_radps;
  return sum / n;
}

}  // namespace mimic::backend
