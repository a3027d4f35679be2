#pragma once
// The normalized sum of squared differences (NSSD) between two equal-size grey patches, by
// its definition. This is the reference the fast scorer (PatchTemplate) is tested against.
//
// With n pixels, means mu and population standard deviations sigma (divide by n, not n - 1):
//   NSSD(a, b) = (1/n) * sum_i ((a_i - mu_a) / sigma_a - (b_i - mu_b) / sigma_b)^2
// i.e. the mean squared difference of the two zero-mean, unit-variance patches. Expanding,
// NSSD = 2 - 2 * ncc, where ncc is the normalized cross-correlation (Pearson's r) of the two
// patches, so NSSD lies in [0, 4]: 0 for patches equal up to gain and offset (b = g a + c,
// g > 0), 2 for uncorrelated patches, 4 for inverted ones (g < 0). SceneLib's
// correlate2_warning computes the same number; it accepts a match at NSSD <= 0.4
// (CORRTHRESH2), i.e. ncc >= 0.8. A flat patch (sigma = 0) has no normalized form: its NSSD is
// +infinity, so it never passes a threshold.

#include <opencv2/core.hpp>

namespace mimic::frontend {

// The largest NSSD two patches can have (an inverted copy, ncc = −1).
inline constexpr double kMaxNormalizedSsd = 4.0;

struct PatchStatistics {
  double mean_grey = 0.0;
  double stddev_grey = 0.0;  // population standard deviation, grey levels
};

// Mean and population standard deviation of a CV_8UC1 patch (CHECKed).
PatchStatistics ComputePatchStatistics(const cv::Mat& patch);

// NSSD(a, b) as defined above, computed literally in double precision. CHECKs that both
// patches are CV_8UC1 of the same size. +infinity when either patch is flat.
double NormalizedSsd(const cv::Mat& a, const cv::Mat& b);

}  // namespace mimic::frontend
