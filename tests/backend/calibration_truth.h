#pragma once
// What the consistency monitor's calibration statistic must be when the focal length is known
// to be wrong by a given factor (backend/smoother/consistency_monitor.h: d² = (ŝ − 1)² / e with
// e = σ_s² − P, the prior variance the window's measurements explained). A Gaussian estimate
// of s shrinks the true offset Δ = s_true − 1 by K = e / σ_s², so ŝ − 1 ≈ K Δ, with a spread
// from the data's noise of sqrt(e P) / σ_s; d² then lies within (|K Δ| ∓ n sd)² / e. A test
// weakened to divide by σ_s² instead of e gives K times that, below the range when K < 1/2.

#include <algorithm>
#include <cmath>

namespace mimic::test {

struct CalibrationTruth {
  double explained = 0.0;        // e = σ_s² − P
  double expected_offset = 0.0;  // K Δ, what ŝ − 1 should be
  double offset_sd = 0.0;        // its spread from the data's noise
  double d2_low = 0.0;           // the range of d² at n sd of the offset
  double d2_high = 0.0;
};

// `true_scale`: the s that would make the told calibration right (1/1.05 for fu, fv told 5 %
// too long); `prior_sigma`: σ_s; `posterior_sigma`: the window's sqrt(P) on s.
inline CalibrationTruth CalibrationFromTruth(double true_scale, double prior_sigma,
                                             double posterior_sigma, double n_sigmas) {
  CalibrationTruth t;
  const double prior = prior_sigma * prior_sigma;
  const double posterior = posterior_sigma * posterior_sigma;
  t.explained = prior - posterior;
  if (t.explained <= 0.0) return t;
  const double K = t.explained / prior;
  t.expected_offset = K * (true_scale - 1.0);
  t.offset_sd = std::sqrt(t.explained * posterior) / prior_sigma;
  const double low = std::max(std::abs(t.expected_offset) - n_sigmas * t.offset_sd, 0.0);
  const double high = std::abs(t.expected_offset) + n_sigmas * t.offset_sd;
  t.d2_low = low * low / t.explained;
  t.d2_high = high * high / t.explained;
  return t;
}

}  // namespace mimic::test
