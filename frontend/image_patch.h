#pragma once
// Square grey patches cut from an image around an integer pixel.
//
// Pixel coordinates are OpenCV's (core/camera.h): (0, 0) is the centre of the top-left pixel,
// u to the right, v down. A patch of odd side s "centred at (u, v)" covers columns
// u - s/2 .. u + s/2 and rows v - s/2 .. v + s/2.

#include <opencv2/core.hpp>

namespace mimic::frontend {

// True when the size_px x size_px patch centred at (u_px, v_px) lies inside the image.
bool PatchFitsInImage(const cv::Size& image_size, int u_px, int v_px, int size_px);

// The rectangle of integer centres whose size_px patch fits in the image (empty when none).
cv::Rect PatchCentreArea(const cv::Size& image_size, int size_px);

// A deep copy (CV_8UC1) of the patch centred at (u_px, v_px). CHECKs that the image is
// CV_8UC1 and that the patch fits.
cv::Mat CopyPatch(const cv::Mat& image, int u_px, int v_px, int size_px);

}  // namespace mimic::frontend
