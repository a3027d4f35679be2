#include "frontend/window_sums.h"

#include <glog/logging.h>

namespace mimic::frontend {

WindowSums::WindowSums(const cv::Mat& image, const cv::Rect& centres, int window_px) : centres_(centres) {
  CHECK_EQ(image.type(), CV_8UC1);
  CHECK_EQ(window_px % 2, 1);
  const int half = window_px / 2;
  const cv::Rect covered(centres.x - half, centres.y - half, centres.width + 2 * half, centres.height + 2 * half);
  CHECK_EQ(covered & cv::Rect(0, 0, image.cols, image.rows), covered) << "windows leave the image";
  const int width = centres.width;
  // Along rows: the window-wide sums of every covered row, at each centre column.
  std::vector<std::int32_t> row_sum(static_cast<size_t>(covered.height) * width);
  std::vector<std::int32_t> row_sum_sq(row_sum.size());
  for (int r = 0; r < covered.height; ++r) {
    const uchar* row = image.ptr<uchar>(covered.y + r) + covered.x;
    std::int32_t s = 0, s2 = 0;
    for (int c = 0; c < window_px; ++c) {
      s += row[c];
      s2 += row[c] * row[c];
    }
    std::int32_t* out = &row_sum[static_cast<size_t>(r) * width];
    std::int32_t* out_sq = &row_sum_sq[static_cast<size_t>(r) * width];
    out[0] = s;
    out_sq[0] = s2;
    for (int j = 1; j < width; ++j) {
      const int enter = row[j + window_px - 1];
      const int leave = row[j - 1];
      s += enter - leave;
      s2 += enter * enter - leave * leave;
      out[j] = s;
      out_sq[j] = s2;
    }
  }
  // Down columns: window-high sums of the row sums.
  sum_.assign(static_cast<size_t>(centres.height) * width, 0);
  sum_sq_.assign(sum_.size(), 0);
  for (int r = 0; r < window_px; ++r) {
    for (int j = 0; j < width; ++j) {
      sum_[j] += row_sum[static_cast<size_t>(r) * width + j];
      sum_sq_[j] += row_sum_sq[static_cast<size_t>(r) * width + j];
    }
  }
  for (int i = 1; i < centres.height; ++i) {
    const size_t prev = static_cast<size_t>(i - 1) * width;
    const size_t cur = static_cast<size_t>(i) * width;
    const size_t enter = static_cast<size_t>(i + window_px - 1) * width;
    const size_t leave = static_cast<size_t>(i - 1) * width;
    for (int j = 0; j < width; ++j) {
      sum_[cur + j] = sum_[prev + j] + row_sum[enter + j] - row_sum[leave + j];
      sum_sq_[cur + j] = sum_sq_[prev + j] + row_sum_sq[enter + j] - row_sum_sq[leave + j];
    }
  }
}

}  // namespace mimic::frontend
