#pragma once
// A camera frame on disk, not yet decoded: datasets hold thousands of frames, so images are
// read only when a consumer pulls them (a 752x480 grey frame is 350 kB; 2000 of them, 700 MB).

#include <opencv2/core.hpp>
#include <string>

#include "core/samples.h"
#include "core/time.h"

namespace mimic::core {

struct CameraFrameRef {
  Timestamp_ns t_ns = 0;
  std::string path;  // the image file
};

// Decodes the frame as 8-bit grey (cv::IMREAD_GRAYSCALE). When `expected_size` is not empty
// (the calibration's resolution), the image must have that size. Throws core::Error naming
// the image file when it is missing, does not decode or has the wrong size.
CameraFrame LoadCameraFrame(const CameraFrameRef& ref, cv::Size expected_size = cv::Size());

}  // namespace mimic::core
