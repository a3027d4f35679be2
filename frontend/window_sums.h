#pragma once
// Sums of grey values and of their squares over the square window centred at every pixel of
// a rectangle, by sliding sums (first along rows, then down columns): about eight additions
// per pixel of the rectangle grown by half a window, instead of 2 n per centre. Active search
// takes the patch mean and spread of its candidates from here, so that its per-candidate work
// is only the cross term with the template.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace mimic::frontend {

class WindowSums {
 public:
  // `centres`: the rectangle of window centres; every window must fit in the CV_8UC1 image
  // (CHECKed). window_px is odd.
  WindowSums(const cv::Mat& image, const cv::Rect& centres, int window_px);

  // Sum of the window's grey values, and of their squares, at a centre inside the rectangle.
  // 32 bits suffice: a 63x63 window of 255s sums squares to 2.6e8.
  std::int32_t sum(int u_px, int v_px) const { return sum_[Index(u_px, v_px)]; }
  std::int32_t sum_sq(int u_px, int v_px) const { return sum_sq_[Index(u_px, v_px)]; }

 private:
  size_t Index(int u_px, int v_px) const {
    return static_cast<size_t>(v_px - centres_.y) * centres_.width + (u_px - centres_.x);
  }
  cv::Rect centres_;
  std::vector<std::int32_t> sum_;
  std::vector<std::int32_t> sum_sq_;
};

}  // namespace mimic::frontend
