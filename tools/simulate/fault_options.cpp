#include "tools/simulate/fault_options.h"

#include <sstream>

#include "core/rotation.h"
#include "tools/simulate/config_util.h"

namespace mimic::tools::simulate {

namespace {

using core::ConfigNode;

// The focal scale's open interval: a factor of two either way is far beyond any real
// calibration error, and keeps the recorded focal length positive and usable.
constexpr double kMinFocalScale = 0.5;
constexpr double kMaxFocalScale = 2.0;
// The mount error's norm must stay below this (exclusive): a calibration error, not a
// different mounting.
constexpr double kMaxMountError_deg = 30.0;

constexpr char kFocalScaleKey[] = "camera_focal_scale";
constexpr char kMountErrorKey[] = "orientation_mount_error_deg";

}  // namespace

bool FaultOptions::Any() const {
  return camera_focal_scale != 1.0 || !orientation_mount_error_S_rad.isZero(0.0);
}

FaultOptions LoadFaultOptions(const ConfigNode& node) {
  FaultOptions f;
  // The getters reject non-finite values; the bounds are exclusive, which core::Range is not.
  f.camera_focal_scale = node.GetDouble(kFocalScaleKey, f.camera_focal_scale);
  if (!(f.camera_focal_scale > kMinFocalScale && f.camera_focal_scale < kMaxFocalScale)) {
    std::ostringstream message;
    message << "value " << f.camera_focal_scale << " must be in (" << kMinFocalScale << ", " << kMaxFocalScale
            << "), exclusive";
    node.Fail(kFocalScaleKey, message.str());
  }
  const Eigen::Vector3d error_deg = GetVector3(node, kMountErrorKey, Eigen::Vector3d::Zero());
  if (!(error_deg.norm() < kMaxMountError_deg)) {
    std::ostringstream message;
    message << "the rotation's norm " << error_deg.norm() << " deg must be below " << kMaxMountError_deg << " deg";
    node.Fail(kMountErrorKey, message.str());
  }
  f.orientation_mount_error_S_rad = error_deg * kRadiansPerDegree;
  return f;
}

core::CameraCalibration RecordedCameraCalibration(const core::CameraCalibration& camera,
                                                  const FaultOptions& faults) {
  core::CameraCalibration recorded = camera;
  recorded.fu_px *= faults.camera_focal_scale;
  recorded.fv_px *= faults.camera_focal_scale;
  return recorded;
}

InertialUnitOptions MountedInertialUnit(const InertialUnitOptions& nominal, const FaultOptions& faults) {
  // Without an error the unit is returned as it is, so that a clean run's files stay
  // byte-identical to those of a scenario without the section.
  if (faults.orientation_mount_error_S_rad.isZero(0.0)) return nominal;
  InertialUnitOptions mounted = nominal;
  // The error is a rotation of S about its own (nominal) axes, so it multiplies on the right.
  mounted.q_IS = (nominal.q_IS * core::QuatFromRotationVector(faults.orientation_mount_error_S_rad)).normalized();
  return mounted;
}

std::string DescribeFaults(const FaultOptions& faults) {
  const Eigen::Vector3d error_deg = faults.orientation_mount_error_S_rad / kRadiansPerDegree;
  std::ostringstream out;
  out << kFocalScaleKey << " " << faults.camera_focal_scale << ", " << kMountErrorKey << " [" << error_deg.x()
      << ", " << error_deg.y() << ", " << error_deg.z() << "]";
  return out.str();
}

}  // namespace mimic::tools::simulate
