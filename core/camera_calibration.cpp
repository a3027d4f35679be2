#include "core/camera_calibration.h"

#include <cmath>

#include "core/sensor_calibration.h"

namespace mimic::core {

namespace {
const char* const kRadialTangential = "radial-tangential";
const char* const kDavisonRadial = "davison-radial";
const char* const kNoDistortion = "none";
// The largest image side a calibration may state [px]: beyond the largest camera sensors
// (~14000 px), so a larger one is a typo, and an image of it still fits in memory. Without a
// bound, 200000x200000 ended in std::bad_alloc and 2e9 overflowed the int (issue 23).
constexpr double kMaxImageSidePx = 16384;
}  // namespace

CameraCalibration LoadCameraCalibration(const ConfigNode& node) {
  CameraCalibration calib;
  node.RequireString("camera_model", {"pinhole"});
  const Eigen::VectorXd resolution =
      node.RequireVector("resolution", 2, Range::Between(1.0, kMaxImageSidePx));
  if (resolution[0] != std::floor(resolution[0]) || resolution[1] != std::floor(resolution[1])) {
    node.Fail("resolution", "expected whole numbers of pixels");
  }
  calib.width_px = static_cast<int>(resolution[0]);
  calib.height_px = static_cast<int>(resolution[1]);
  const Eigen::VectorXd k = node.RequireVector("intrinsics", 4);
  if (k[0] <= 0.0 || k[1] <= 0.0) node.Fail("intrinsics", "focal lengths must be positive");
  calib.fu_px = k[0];
  calib.fv_px = k[1];
  calib.cu_px = k[2];
  calib.cv_px = k[3];

  const std::string model =
      node.RequireString("distortion_model", {kRadialTangential, kDavisonRadial, kNoDistortion});
  if (model == kRadialTangential) {
    calib.distortion = DistortionModel::kRadialTangential;
    calib.radtan = node.RequireVector("distortion_coefficients", 4);
  } else if (model == kDavisonRadial) {
    calib.distortion = DistortionModel::kDavisonRadial;
    calib.kd1_per_px2 = node.RequireVector("distortion_coefficients", 1, Range::AtLeast(0.0))[0];
  } else {
    calib.distortion = DistortionModel::kNone;
    if (node.Has("distortion_coefficients")) {
      node.Fail("distortion_coefficients", "distortion_model 'none' takes no coefficients");
    }
  }

  calib.T_BS = LoadSensorPose(node);
  calib.rate_hz = node.GetDouble("rate_hz", 0.0, Range::AtLeast(0.0));
  calib.exposure_s = node.GetDouble("exposure_s", 0.0, Range::AtLeast(0.0));
  calib.noise_sigma_grey = node.GetDouble("noise_sigma_grey", 0.0, Range::AtLeast(0.0));
  return calib;
}

}  // namespace mimic::core
