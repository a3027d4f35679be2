#include "core/camera_frame_ref.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace mimic::core {

namespace {
std::string SizeText(const cv::Size& size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}
}  // namespace

CameraFrame LoadCameraFrame(const CameraFrameRef& ref, cv::Size expected_size) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(ref.path, ec)) ThrowFileError(ref.path, "image not found");
  CameraFrame frame;
  frame.t_ns = ref.t_ns;
  frame.source = ref.path;
  try {
    frame.image = cv::imread(ref.path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    // Some codecs throw on corrupt data instead of returning an empty image.
    ThrowFileError(ref.path, "cannot decode image: " + e.msg);
  }
  if (frame.image.empty())
    ThrowFileError(ref.path, "cannot decode image (corrupt or not an image)");
  if (!expected_size.empty() && frame.image.size() != expected_size) {
    ThrowFileError(ref.path, "image is " + SizeText(frame.image.size()) +
                                 " px, the calibration says " + SizeText(expected_size));
  }
  return frame;
}

}  // namespace mimic::core
