#include "frontend/patch_template.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/hal/intrin.hpp>

namespace mimic::frontend {

namespace {

// Pixels per SIMD load: 8 grey values widened to 16 bits fill one 128-bit register.
constexpr int kLanes = 8;
constexpr std::uint16_t kCountColumn = 0xFFFF;
// Runs of candidates (CrossSumsOfRun) load 16 pixels of a patch row at once and let
// kGroup neighbouring candidates share the load, each taking it shifted by 0..kGroup-1
// pixels; so a patch row plus kGroup - 1 pixels must fit in one load.
constexpr int kRowLoadPx = 16;
constexpr int kGroup = 4;
constexpr int kMaxGroupedSizePx = kRowLoadPx - (kGroup - 1);

#if CV_SIMD128
// Adds one patch row's products for the candidate kShift pixels right of the load's start.
template <int kShift>
inline cv::v_int32x4 RowProducts(const cv::v_uint8x16& row, const cv::v_int16x8& t_low,
                                 const cv::v_int16x8& t_high, const cv::v_int32x4& acc) {
  cv::v_uint16x8 low, high;
  cv::v_expand(cv::v_rotate_right<kShift>(row), low, high);
  return cv::v_dotprod(cv::v_reinterpret_as_s16(high), t_high,
                       cv::v_dotprod(cv::v_reinterpret_as_s16(low), t_low, acc));
}
#endif

}  // namespace

PatchTemplate::PatchTemplate(const cv::Mat& patch) {
  CHECK_EQ(patch.type(), CV_8UC1) << "patches are 8-bit grey";
  CHECK_EQ(patch.rows, patch.cols) << "patches are square";
  CHECK_EQ(patch.rows % 2, 1) << "patches have a centre pixel (odd side)";
  CHECK_LE(patch.rows, kMaxSizePx);
  patch_ = patch.clone();
  size_px_ = patch.rows;
  const std::int64_t n = static_cast<std::int64_t>(size_px_) * size_px_;
  std::int64_t sum_sq = 0;
  for (int r = 0; r < size_px_; ++r) {
    const uchar* row = patch_.ptr<uchar>(r);
    for (int c = 0; c < size_px_; ++c) {
      sum_ += row[c];
      sum_sq += row[c] * row[c];
    }
  }
  n_var_ = n * sum_sq - sum_ * sum_;
  mean_grey_ = static_cast<double>(sum_) / static_cast<double>(n);
  stddev_grey_ = std::sqrt(static_cast<double>(n_var_)) / static_cast<double>(n);

  if (size_px_ <= kMaxGroupedSizePx) {
    row_template_.assign(static_cast<size_t>(size_px_) * kRowLoadPx, 0);
    for (int r = 0; r < size_px_; ++r) {
      for (int c = 0; c < size_px_; ++c) {
        row_template_[static_cast<size_t>(r) * kRowLoadPx + c] = static_cast<std::int16_t>(patch_.at<uchar>(r, c));
      }
    }
  }
  if (size_px_ < kLanes) return;  // too narrow for a load: ScoreAt falls back to scalar
  for (int start = 0; start < size_px_; start += kLanes) {
    chunk_offsets_.push_back(std::min(start, size_px_ - kLanes));
  }
  const int num_chunks = static_cast<int>(chunk_offsets_.size());
  chunk_template_.assign(static_cast<size_t>(size_px_) * num_chunks * kLanes, 0);
  chunk_mask_.assign(static_cast<size_t>(num_chunks) * kLanes, 0);
  for (int k = 0; k < num_chunks; ++k) {
    const int first_new_column = k * kLanes;  // columns before this belong to earlier loads
    for (int lane = 0; lane < kLanes; ++lane) {
      const int column = chunk_offsets_[k] + lane;
      if (column < first_new_column) continue;
      chunk_mask_[k * kLanes + lane] = kCountColumn;
      for (int r = 0; r < size_px_; ++r) {
        chunk_template_[(static_cast<size_t>(r) * num_chunks + k) * kLanes + lane] =
            static_cast<std::int16_t>(patch_.at<uchar>(r, column));
      }
    }
  }
}

PatchScore PatchTemplate::ScoreFromSums(const Sums& sums) const {
  const std::int64_t n = static_cast<std::int64_t>(size_px_) * size_px_;
  const std::int64_t n_var_image = n * sums.image_sq - sums.image * sums.image;
  PatchScore score;
  score.stddev_grey = std::sqrt(static_cast<double>(n_var_image)) / static_cast<double>(n);
  if (n_var_image <= 0 || n_var_ <= 0) {
    score.normalized_ssd = std::numeric_limits<double>::infinity();
    return score;
  }
  const double n_cov = static_cast<double>(n * sums.cross - sum_ * sums.image);
  const double ncc = n_cov / std::sqrt(static_cast<double>(n_var_) * static_cast<double>(n_var_image));
  score.normalized_ssd = 2.0 - 2.0 * ncc;
  return score;
}

PatchTemplate::Sums PatchTemplate::SumsAtScalar(const cv::Mat& image, int u_px, int v_px) const {
  const int half_px = half_size_px();
  Sums sums;
  for (int r = 0; r < size_px_; ++r) {
    const uchar* image_row = image.ptr<uchar>(v_px - half_px + r) + (u_px - half_px);
    const uchar* template_row = patch_.ptr<uchar>(r);
    for (int c = 0; c < size_px_; ++c) {
      const int g = image_row[c];
      sums.image += g;
      sums.image_sq += g * g;
      sums.cross += g * template_row[c];
    }
  }
  return sums;
}

PatchTemplate::Sums PatchTemplate::SumsAt(const cv::Mat& image, int u_px, int v_px) const {
#if CV_SIMD128
  if (chunk_offsets_.empty()) return SumsAtScalar(image, u_px, v_px);
  const int half_px = half_size_px();
  const int num_chunks = static_cast<int>(chunk_offsets_.size());
  const cv::v_int16x8 ones = cv::v_setall_s16(1);
  // 32-bit lanes cannot overflow: a patch of at most 63x63 pixels sums to < 2^28 in each.
  cv::v_int32x4 acc_image = cv::v_setzero_s32();
  cv::v_int32x4 acc_image_sq = cv::v_setzero_s32();
  cv::v_int32x4 acc_cross = cv::v_setzero_s32();
  const std::int16_t* template_values = chunk_template_.data();
  for (int r = 0; r < size_px_; ++r) {
    const uchar* image_row = image.ptr<uchar>(v_px - half_px + r) + (u_px - half_px);
    for (int k = 0; k < num_chunks; ++k, template_values += kLanes) {
      const cv::v_int16x8 pixels =
          cv::v_reinterpret_as_s16(cv::v_load_expand(image_row + chunk_offsets_[k]));
      const cv::v_int16x8 counted = pixels & cv::v_reinterpret_as_s16(cv::v_load(&chunk_mask_[k * kLanes]));
      acc_cross = cv::v_dotprod(pixels, cv::v_load(template_values), acc_cross);
      acc_image = cv::v_dotprod(counted, ones, acc_image);
      acc_image_sq = cv::v_dotprod(counted, counted, acc_image_sq);
    }
  }
  Sums sums;
  sums.image = cv::v_reduce_sum(acc_image);
  sums.image_sq = cv::v_reduce_sum(acc_image_sq);
  sums.cross = cv::v_reduce_sum(acc_cross);
  return sums;
#else
  return SumsAtScalar(image, u_px, v_px);
#endif
}

PatchScore PatchTemplate::ScoreAtScalar(const cv::Mat& image, int u_px, int v_px) const {
  return ScoreFromSums(SumsAtScalar(image, u_px, v_px));
}

PatchScore PatchTemplate::ScoreAt(const cv::Mat& image, int u_px, int v_px) const {
  return ScoreFromSums(SumsAt(image, u_px, v_px));
}

std::int64_t PatchTemplate::CrossSumAt(const cv::Mat& image, int u_px, int v_px) const {
#if CV_SIMD128
  if (chunk_offsets_.empty()) return SumsAtScalar(image, u_px, v_px).cross;
  const int half_px = half_size_px();
  const size_t step = image.step;
  const uchar* row = image.ptr<uchar>(v_px - half_px) + (u_px - half_px);
  const std::int16_t* t = chunk_template_.data();
  const int num_chunks = static_cast<int>(chunk_offsets_.size());
  // Two accumulators, so that consecutive multiply-adds do not wait for each other.
  cv::v_int32x4 acc_a = cv::v_setzero_s32();
  cv::v_int32x4 acc_b = cv::v_setzero_s32();
  if (num_chunks == 2) {  // patch sizes 9 to 16, the paper's 11 among them
    const int second = chunk_offsets_[1];
    for (int r = 0; r < size_px_; ++r, row += step, t += 2 * kLanes) {
      acc_a = cv::v_dotprod(cv::v_reinterpret_as_s16(cv::v_load_expand(row)), cv::v_load(t), acc_a);
      acc_b = cv::v_dotprod(cv::v_reinterpret_as_s16(cv::v_load_expand(row + second)), cv::v_load(t + kLanes), acc_b);
    }
  } else {
    for (int r = 0; r < size_px_; ++r, row += step) {
      for (int k = 0; k < num_chunks; ++k, t += kLanes) {
        acc_a = cv::v_dotprod(cv::v_reinterpret_as_s16(cv::v_load_expand(row + chunk_offsets_[k])), cv::v_load(t), acc_a);
      }
    }
  }
  return cv::v_reduce_sum(acc_a + acc_b);
#else
  return SumsAtScalar(image, u_px, v_px).cross;
#endif
}

void PatchTemplate::CrossSumsOfRun(const cv::Mat& image, int v_px, int u_begin_px, int u_end_px,
                                   std::vector<std::int32_t>* cross) const {
  cross->resize(static_cast<size_t>(std::max(0, u_end_px - u_begin_px)));
  int u = u_begin_px;
#if CV_SIMD128
  if (!row_template_.empty()) {
    const int half_px = half_size_px();
    const size_t step = image.step;
    // A group's load starts at its first candidate's left patch column and must not run past
    // the end of the image row. The last group of a run may be partial: its extra
    // candidates are computed (they lie in the same load) but not stored.
    for (; u < u_end_px && u - half_px + kRowLoadPx <= image.cols; u += kGroup) {
      const uchar* row = image.ptr<uchar>(v_px - half_px) + (u - half_px);
      const std::int16_t* t = row_template_.data();
      cv::v_int32x4 acc0 = cv::v_setzero_s32(), acc1 = acc0, acc2 = acc0, acc3 = acc0;
      for (int r = 0; r < size_px_; ++r, row += step, t += kRowLoadPx) {
        const cv::v_uint8x16 pixels = cv::v_load(row);
        const cv::v_int16x8 t_low = cv::v_load(t);
        const cv::v_int16x8 t_high = cv::v_load(t + kLanes);
        acc0 = RowProducts<0>(pixels, t_low, t_high, acc0);
        acc1 = RowProducts<1>(pixels, t_low, t_high, acc1);
        acc2 = RowProducts<2>(pixels, t_low, t_high, acc2);
        acc3 = RowProducts<3>(pixels, t_low, t_high, acc3);
      }
      std::int32_t* out = cross->data() + (u - u_begin_px);
      const int count = std::min(kGroup, u_end_px - u);
      out[0] = cv::v_reduce_sum(acc0);
      if (count > 1) out[1] = cv::v_reduce_sum(acc1);
      if (count > 2) out[2] = cv::v_reduce_sum(acc2);
      if (count > 3) out[3] = cv::v_reduce_sum(acc3);
    }
    u = std::min(u, u_end_px);
  }
#endif
  for (; u < u_end_px; ++u) {
    (*cross)[u - u_begin_px] = static_cast<std::int32_t>(CrossSumAt(image, u, v_px));
  }
}

}  // namespace mimic::frontend
