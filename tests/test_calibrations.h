#pragma once
// The camera calibrations the tests share: the cameras of the recorded data in ../shared/data
// (values from its README.md and EuRoC's cam0/sensor.yaml).

#include <memory>

#include "core/camera.h"
#include "core/camera_calibration.h"

namespace mimic::test {

// SceneLib's "Unibrain wide" camera of Davison's sequence: 320x240, u0 = 162, v0 = 125,
// f·ku = f·kv = 195 px, one-parameter radial distortion kd1 = 9e-6 px^-2.
core::CameraCalibration DavisonCalibration();
// EuRoC V1_01's cam0: 752x480, pinhole with radial-tangential distortion.
core::CameraCalibration EurocCalibration();

std::unique_ptr<core::CameraModel> DavisonCamera();
std::unique_ptr<core::CameraModel> EurocCamera();

}  // namespace mimic::test
