#include "frontend/image_patch.h"

#include <glog/logging.h>

namespace mimic::frontend {

bool PatchFitsInImage(const cv::Size& image_size, int u_px, int v_px, int size_px) {
  const int half_px = size_px / 2;
  return u_px - half_px >= 0 && v_px - half_px >= 0 && u_px + half_px < image_size.width &&
         v_px + half_px < image_size.height;
}

cv::Rect PatchCentreArea(const cv::Size& image_size, int size_px) {
  const int half_px = size_px / 2;
  const int width_px = image_size.width - 2 * half_px;
  const int height_px = image_size.height - 2 * half_px;
  if (width_px <= 0 || height_px <= 0) return cv::Rect();
  return cv::Rect(half_px, half_px, width_px, height_px);
}

cv::Mat CopyPatch(const cv::Mat& image, int u_px, int v_px, int size_px) {
  CHECK_EQ(image.type(), CV_8UC1) << "patches are cut from 8-bit grey images";
  CHECK(PatchFitsInImage(image.size(), u_px, v_px, size_px))
      << "patch of " << size_px << " px at (" << u_px << ", " << v_px << ") leaves the "
      << image.cols << "x" << image.rows << " image";
  const int half_px = size_px / 2;
  return image(cv::Rect(u_px - half_px, v_px - half_px, size_px, size_px)).clone();
}

}  // namespace mimic::frontend
