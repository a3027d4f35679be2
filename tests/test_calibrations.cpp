#include "tests/test_calibrations.h"

namespace mimic::test {

core::CameraCalibration DavisonCalibration() {
  core::CameraCalibration c;
  c.width_px = 320;
  c.height_px = 240;
  c.fu_px = 195.0;
  c.fv_px = 195.0;
  c.cu_px = 162.0;
  c.cv_px = 125.0;
  c.distortion = core::DistortionModel::kDavisonRadial;
  c.kd1_per_px2 = 9e-6;
  return c;
}

core::CameraCalibration EurocCalibration() {
  core::CameraCalibration c;
  c.width_px = 752;
  c.height_px = 480;
  c.fu_px = 458.654;
  c.fv_px = 457.296;
  c.cu_px = 367.215;
  c.cv_px = 248.375;
  c.distortion = core::DistortionModel::kRadialTangential;
  c.radtan = Eigen::Vector4d(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05);
  return c;
}

std::unique_ptr<core::CameraModel> DavisonCamera() { return core::MakeCamera(DavisonCalibration()); }
std::unique_ptr<core::CameraModel> EurocCamera() { return core::MakeCamera(EurocCalibration()); }

}  // namespace mimic::test
