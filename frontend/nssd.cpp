#include "frontend/nssd.h"

#include <glog/logging.h>

#include <cmath>
#include <limits>

namespace mimic::frontend {

PatchStatistics ComputePatchStatistics(const cv::Mat& patch) {
  CHECK_EQ(patch.type(), CV_8UC1);
  CHECK(!patch.empty());
  const double n = static_cast<double>(patch.total());
  double sum = 0.0;
  for (int r = 0; r < patch.rows; ++r) {
    const uchar* row = patch.ptr<uchar>(r);
    for (int c = 0; c < patch.cols; ++c) sum += row[c];
  }
  PatchStatistics stats;
  stats.mean_grey = sum / n;
  double sum_sq_dev = 0.0;
  for (int r = 0; r < patch.rows; ++r) {
    const uchar* row = patch.ptr<uchar>(r);
    for (int c = 0; c < patch.cols; ++c) {
      const double d = row[c] - stats.mean_grey;
      sum_sq_dev += d * d;
    }
  }
  stats.stddev_grey = std::sqrt(sum_sq_dev / n);
  return stats;
}

double NormalizedSsd(const cv::Mat& a, const cv::Mat& b) {
  CHECK_EQ(a.type(), CV_8UC1);
  CHECK_EQ(b.type(), CV_8UC1);
  CHECK(a.size() == b.size()) << "NSSD of patches of different sizes";
  const PatchStatistics sa = ComputePatchStatistics(a);
  const PatchStatistics sb = ComputePatchStatistics(b);
  if (sa.stddev_grey == 0.0 || sb.stddev_grey == 0.0) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (int r = 0; r < a.rows; ++r) {
    const uchar* ra = a.ptr<uchar>(r);
    const uchar* rb = b.ptr<uchar>(r);
    for (int c = 0; c < a.cols; ++c) {
      const double d = (ra[c] - sa.mean_grey) / sa.stddev_grey - (rb[c] - sb.mean_grey) / sb.stddev_grey;
      sum += d * d;
    }
  }
  return sum / static_cast<double>(a.total());
}

}  // namespace mimic::frontend
