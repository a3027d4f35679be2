#pragma once
// A feature's patch prepared once, at detection, for scoring against many image positions.
//
// Score = the NSSD of frontend/nssd.h, computed from exact integer sums:
//   ncc  = (n S_TI - S_T S_I) / sqrt((n S_TT - S_T^2) (n S_II - S_I^2)),  NSSD = 2 - 2 ncc,
// with S_T = sum of template pixels, S_TT of their squares, S_I and S_II the same over the
// image patch, S_TI the sum of products, n the pixel count. All sums are integers (8-bit
// pixels), so the score equals the definition up to the final double rounding, and the
// template's own sums are computed once. Sums over the image patch take 8 pixels at a time
// (OpenCV's universal intrinsics: SSE2 / NEON multiply-adds of 16-bit values; scalar where
// neither exists). Searches go further (CrossSumAt, RankKey): S_I and S_II of all candidates
// come from sliding window sums, so per candidate only S_TI is accumulated, and candidates
// are ranked without square roots.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace mimic::frontend {

struct PatchScore {
  double normalized_ssd = 0.0;  // +infinity when the image patch is flat
  double stddev_grey = 0.0;     // population standard deviation of the image patch
};

class PatchTemplate {
 public:
  // Sums over larger patches could overflow the 32-bit SIMD lanes and window sums.
  static constexpr int kMaxSizePx = 63;

  // `patch`: CV_8UC1, square, odd side of at most kMaxSizePx (CHECKed). It is copied.
  explicit PatchTemplate(const cv::Mat& patch);

  const cv::Mat& patch() const { return patch_; }
  int size_px() const { return size_px_; }
  int half_size_px() const { return size_px_ / 2; }
  double mean_grey() const { return mean_grey_; }
  double stddev_grey() const { return stddev_grey_; }

  // The score of the image patch centred at (u_px, v_px), which must fit in the image (not
  // checked here: callers iterate over frontend::PatchCentreArea). `image` is CV_8UC1.
  PatchScore ScoreAt(const cv::Mat& image, int u_px, int v_px) const;

  // The same by plain scalar loops; the reference for ScoreAt in tests.
  PatchScore ScoreAtScalar(const cv::Mat& image, int u_px, int v_px) const;

  // Search support (frontend/active_search.cpp), where the image patch's S_I and S_II come
  // from frontend::WindowSums and only the cross term is computed per position.
  // S_TI of the image patch centred at (u_px, v_px); same preconditions as ScoreAt.
  std::int64_t CrossSumAt(const cv::Mat& image, int u_px, int v_px) const;
  // S_TI at the centres u_begin_px .. u_end_px - 1 of row v_px, into cross[0 ..] (resized).
  // Neighbouring candidates share their pixel loads (4 per 16-pixel load), which halves the
  // work per candidate; it never reads outside the image rows.
  void CrossSumsOfRun(const cv::Mat& image, int v_px, int u_begin_px, int u_end_px,
                      std::vector<std::int32_t>* cross) const;
  // n S_II - S_I^2, n^2 times the image patch's variance.
  std::int64_t ImageNVariance(std::int64_t image_sum, std::int64_t image_sq_sum) const {
    return pixel_count() * image_sq_sum - image_sum * image_sum;
  }
  // n S_TI - S_T S_I, n^2 times the covariance of template and image patch. With
  // ncc = n_cov / sqrt(n_var_T n_var_I), the NSSD falls as n_cov |n_cov| / n_var_I grows,
  // which ranks candidates without square roots.
  std::int64_t NCovariance(std::int64_t image_sum, std::int64_t cross_sum) const {
    return pixel_count() * cross_sum - sum_ * image_sum;
  }
  std::int64_t pixel_count() const { return static_cast<std::int64_t>(size_px_) * size_px_; }

 private:
  struct Sums {
    std::int64_t image = 0;          // S_I
    std::int64_t image_sq = 0;       // S_II
    std::int64_t cross = 0;          // S_TI
  };
  Sums SumsAt(const cv::Mat& image, int u_px, int v_px) const;
  Sums SumsAtScalar(const cv::Mat& image, int u_px, int v_px) const;
  PatchScore ScoreFromSums(const Sums& sums) const;

  cv::Mat patch_;
  int size_px_ = 0;
  std::int64_t sum_ = 0;             // S_T
  std::int64_t n_var_ = 0;           // n S_TT - S_T^2 (n^2 times the variance)
  double mean_grey_ = 0.0;
  double stddev_grey_ = 0.0;

  // Each patch row is read as ceil(size / 8) loads of 8 pixels at column offsets
  // chunk_offsets_ (the last one shifted left so that no load leaves the patch). Columns that
  // an earlier load already covered are zeroed in chunk_template_ and chunk_mask_.
  std::vector<int> chunk_offsets_;
  std::vector<std::int16_t> chunk_template_;  // [row][chunk][8] template values
  std::vector<std::uint16_t> chunk_mask_;     // [chunk][8]: 0xFFFF where the column counts
  // For runs of candidates (patch sizes up to 13): each row as 16 values, zero-padded.
  std::vector<std::int16_t> row_template_;
};

}  // namespace mimic::frontend
