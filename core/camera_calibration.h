#pragma once
// Intrinsic and extrinsic calibration of the interface camera, as EuRoC's cam0/sensor.yaml
// writes it (the same keys are used in mimic's own configs):
//   camera_model: pinhole
//   intrinsics: [fu, fv, cu, cv]              # px, OpenCV optical frame
//   distortion_model: radial-tangential       # coefficients [k1, k2, p1, p2] (OpenCV)
//                   | davison-radial          # coefficients [kd1] in px^-2 (SceneLib)
//                   | none
//   distortion_coefficients: [...]
//   resolution: [width, height]               # px
//   T_BS: {rows: 4, cols: 4, data: [...]}     # sensor (camera) pose in the body frame
//   rate_hz: 20
//   exposure_s: 0.02                          # optional: shutter time (0 = unknown)
//   noise_sigma_grey: 2.0                     # optional: image noise std in grey levels

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "core/config.h"

namespace mimic::core {

enum class DistortionModel { kNone, kRadialTangential, kDavisonRadial };

struct CameraCalibration {
  int width_px = 0;
  int height_px = 0;
  double fu_px = 0.0;  // focal length times horizontal pixel density (the paper's f*ku)
  double fv_px = 0.0;  // focal length times vertical pixel density (the paper's f*kv)
  double cu_px = 0.0;  // principal point (the paper's u0, v0)
  double cv_px = 0.0;
  DistortionModel distortion = DistortionModel::kNone;
  Eigen::Vector4d radtan = Eigen::Vector4d::Zero();  // k1, k2, p1, p2 (radial-tangential)
  double kd1_per_px2 = 0.0;                          // Davison's one-parameter radial model
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  double rate_hz = 0.0;  // 0 when unknown
  // How the images were formed, where known (simulated data writes them): the shutter time,
  // over which motion blurs, and the std of the additive image noise. 0 when unknown.
  double exposure_s = 0.0;
  double noise_sigma_grey = 0.0;
};

// Reads the keys above from `node` (a sensor.yaml root or a config section). T_BS and rate_hz
// are optional (identity, 0); the rest are required.
CameraCalibration LoadCameraCalibration(const ConfigNode& node);

}  // namespace mimic::core
