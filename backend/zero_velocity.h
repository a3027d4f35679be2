#pragma once
// Zero-velocity updates (not in the paper): while the inertial unit is at rest, the velocity is
// measured as zero. Why: when the user stands in front of a view whose depths vision does not
// know yet (after a turn, with inverse-depth features whose ρ may still be ~0), nothing but the
// accelerometer holds the position, and the acceleration a and the bias b are only observable
// together (h_a = a + b): a bias uncertain by 0.1 m/s² lets the position run off by
// ½·0.1·t², 1.25 m in 5 s. At rest v = 0 is known, as in pedestrian dead reckoning.
//
// The detector (Skog et al., "Zero-velocity detection: an algorithm evaluation", 2010, in its
// simplest form): over the samples of the last window_s,
//   T = (1/N) Σ_k ( |f_k − f̄|² / σ_a² + |ω_k|² / σ_ω² ),
// with σ_a and σ_ω the filter's own per-sample noise models (measurement_noise.sigma_accel_mps2,
// sigma_gyro_radps). At rest T is about (3 σ_f² / σ_a² + 3 σ_ω,true² / σ_ω²) ≤ 6 when the noise
// models are not optimistic; walking adds the gait's 2-3 m/s² and head turns their rate, which
// put T far above. The unit is at rest when T < max_statistic and the window is full.
// The measurement: z = 0, h = v^W, H = I on v_W, R = sigma_velocity_mps² I₃.

#include <Eigen/Core>
#include <deque>

#include "backend/ekf_state.h"
#include "backend/measurement_stack.h"
#include "core/samples.h"

namespace mimic::backend {

struct ZeroVelocityOptions {
  bool enabled = false;             // not in the paper
  double window_s = 0.5;            // samples the detector looks at [s]
  double max_statistic = 6.0;       // at rest while T is below this (6: the noise models' bound)
  double sigma_velocity_mps = 0.01; // the zero velocity's std at rest [m/s]
};

class StationarityDetector {
 public:
  StationarityDetector(const ZeroVelocityOptions& options, double sigma_accel_mps2, double sigma_gyro_radps);
  void Add(const core::InertialSample& sample);
  // T over the window; +inf until the window holds window_s of samples.
  double Statistic() const;
  bool AtRest() const { return Statistic() < options_.max_statistic; }

 private:
  ZeroVelocityOptions options_;
  double sigma_accel_mps2_;
  double sigma_gyro_radps_;
  std::deque<core::InertialSample> window_;
};

// Appends z = 0 for h = v_W with R = sigma² I₃.
void AppendZeroVelocityMeasurement(const EkfState& state, double sigma_mps, MeasurementStack* stack);

}  // namespace mimic::backend
