#pragma once
// The filter-consistency monitor. For each keyframe the smoother settles it computes the
// Mahalanobis distance of the filter's pose (and of each point both hold) from the smoother's,
// under the filter's own covariance,
//   d² = [Δp; Δθ]ᵀ P_pose⁻¹ [Δp; Δθ] + Σ_f Δp_fᵀ P_f⁻¹ Δp_f,
// P_pose the filter's joint 6x6 covariance of position and orientation, and pools it over the
// last window_keyframes settled keyframes; it pools the filter's normalized innovations
// squared per sensor stream over nis_window_s. A consistent
// filter keeps each pooled sum below the χ² quantile of its degrees of freedom: the smoother,
// having seen the keyframe's future too, is closer to the truth than the filter, so its
// difference from the filter is at most the filter's error. Any sum above the
// doubtful_probability quantile gives "doubtful", above inconsistent_probability
// "inconsistent"; the verdict is the worst of the tests.
//
// The calibration test treats the camera's focal length the same way. The filter takes the
// calibration's f̂ as exact; the smoother estimates f = s f̂ with the calibration's prior
// s = 1 ± σ_s and everything the window (and, through marginalization, the run so far) holds.
// A wrong f̂ is invisible to the pose test, since without s the smoother fits the same camera,
// and to the image NIS, since the map absorbs it; it does show as rotations the images see
// f/f̂ times larger than the gyro and the orientation sensor do. The test is that of the
// calibration's prior against the measurements. With P = Var(s) the posterior variance, the
// prior's residual ŝ − 1 has variance σ_s² − P when f̂ is right. (In linear-Gaussian least
// squares the measurements alone say s_m ± σ_m, ŝ − 1 = w (s_m − 1) with w = 1 − P/σ_s², and
// Var(s_m − 1) = σ_m² + σ_s².) So
//   d²_f = (ŝ − 1)² / (σ_s² − P),  1 dof,
// which is (s_m − 1)² / (σ_m² + σ_s²): the measurements' focal length against the
// calibration's, each with its own uncertainty. A shrunken ŝ (a strong prior, weak data) does
// not hide a fault: the denominator shrinks with it. No verdict until the measurements have
// removed min_calibration_information of σ_s² (below it the ratio is noise over noise).
// Against a truth of exactly 1 the test is conservative by the factor 1 − w.

#include <cstdint>
#include <deque>
#include <string>

#include "backend/smoother/sliding_window_smoother.h"
#include "backend/smoother/smoother_options.h"

namespace mimic::backend::smoother {

enum class ConsistencyLevel { kConsistent, kDoubtful, kInconsistent };
const char* ToString(ConsistencyLevel level);  // "consistent", "doubtful", "inconsistent"

// One pooled test: the statistic, its degrees of freedom and the two bounds.
struct PooledTest {
  double statistic = 0.0;
  int dof = 0;
  double doubtful_bound = 0.0;
  double inconsistent_bound = 0.0;
  ConsistencyLevel level = ConsistencyLevel::kConsistent;
};

struct ConsistencyReport {
  std::int64_t frame = 0;      // the settled keyframe
  core::Timestamp_ns t_ns = 0;
  double pose_nees = 0.0;      // this keyframe's pose, 6 dof
  double feature_nees = 0.0;   // this keyframe's shared points
  int features = 0;
  PooledTest nees;             // pose (+ features) over the window
  PooledTest nis_image;
  PooledTest nis_orientation;
  PooledTest nis_inertial;
  double focal_scale = 1.0;    // the smoother's s (f = s f̂)
  double focal_scale_sigma = 0.0;  // √Var(s), 0 when unknown
  PooledTest calibration;      // d²_f, 1 dof (dof 0 when s is held at 1 or has no variance)
  // The window's own fit (reprojection χ² per residual), logged for diagnosis.
  double reprojection_chi2_per_residual = 0.0;
  double orientation_chi2_per_residual = 0.0;
  double accel_chi2_per_residual = 0.0;
  double gyro_chi2_per_residual = 0.0;
  ConsistencyLevel level = ConsistencyLevel::kConsistent;
  std::string reason;          // the tests at the verdict's level, e.g. "nees+nis_image"
};

class ConsistencyMonitor {
 public:
  // sigma_focal_scale: the smoother's prior σ_s on the focal scale (0: s is held, no test).
  ConsistencyMonitor(const ConsistencyOptions& options, double sigma_focal_scale);
  ConsistencyReport Add(const SettledKeyframe& settled);

 private:
  struct Entry {
    core::Timestamp_ns t_ns = 0;
    double nees = 0.0;
    int nees_dof = 0;
    InnovationTally innovations;
  };
  PooledTest Test(double statistic, int dof, bool enough) const;

  ConsistencyOptions options_;
  double sigma_focal_scale_;
  std::deque<Entry> entries_;
};

}  // namespace mimic::backend::smoother
