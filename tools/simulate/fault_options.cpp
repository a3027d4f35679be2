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

// A camera stamp late by more than half a second is a broken clock, not a latency; a drift of
// more than 1 % is not a clock's (crystals drift by ~1e-5 to 1e-4).
constexpr double kMaxStampOffset_s = 0.5;
constexpr double kMaxStampDrift = 0.01;

constexpr char kFocalScaleKey[] = "camera_focal_scale";
constexpr char kStampOffsetKey[] = "camera_stamp_offset_s";
constexpr char kStampDriftKey[] = "camera_stamp_drift_s_per_s";
constexpr char kMountErrorKey[] = "orientation_mount_error_deg";
constexpr char kOccluderKey[] = "occluder";
constexpr char kDropoutsKey[] = "dropouts";

}  // namespace

bool FaultOptions::AnyCalibration() const {
  return camera_focal_scale != 1.0 || !orientation_mount_error_S_rad.isZero(0.0) ||
         camera_stamp_offset_s != 0.0 || camera_stamp_drift_s_per_s != 0.0;
}

bool FaultOptions::AnyScene() const { return occluder.enabled() || image.Any() || dropouts.Any(); }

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
  // Late, never early: the recorded stamps stay at or after the true ones (and non-negative).
  f.camera_stamp_offset_s = node.GetDouble(kStampOffsetKey, f.camera_stamp_offset_s,
                                           core::Range::Between(0.0, kMaxStampOffset_s));
  f.camera_stamp_drift_s_per_s = node.GetDouble(kStampDriftKey, f.camera_stamp_drift_s_per_s,
                                                core::Range::Between(0.0, kMaxStampDrift));
  if (node.Has(kOccluderKey)) f.occluder = LoadOccluderOptions(node.Section(kOccluderKey));
  f.image = LoadImageFaultOptions(node);
  if (node.Has(kDropoutsKey)) f.dropouts = LoadDropoutOptions(node.Section(kDropoutsKey));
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

core::Timestamp_ns RecordedCameraStamp_ns(core::Timestamp_ns t_ns, const FaultOptions& faults) {
  const double late_s = faults.camera_stamp_offset_s +
                        faults.camera_stamp_drift_s_per_s * core::NanosecondsToSeconds(t_ns);
  return t_ns + core::SecondsToNanoseconds(late_s);
}

std::string DescribeFaults(const FaultOptions& faults) {
  const Eigen::Vector3d error_deg = faults.orientation_mount_error_S_rad / kRadiansPerDegree;
  std::ostringstream out;
  out << kFocalScaleKey << " " << faults.camera_focal_scale << ", " << kMountErrorKey << " [" << error_deg.x()
      << ", " << error_deg.y() << ", " << error_deg.z() << "], " << kStampOffsetKey << " "
      << faults.camera_stamp_offset_s << ", " << kStampDriftKey << " " << faults.camera_stamp_drift_s_per_s;
  return out.str();
}

std::string DescribeSceneFaults(const FaultOptions& faults) {
  std::ostringstream out;
  const char* separator = "";
  if (faults.occluder.enabled()) {
    out << "occluder (" << faults.occluder.waypoints.size() << " waypoints, " << faults.occluder.first_s() << "-"
        << faults.occluder.last_s() << " s)";
    separator = ", ";
  }
  const LightChangeOptions& light = faults.image.light_change;
  if (light.enabled()) {
    out << separator << "light_change to " << light.level << " at " << light.start_s << "-" << light.end_s() << " s";
    separator = ", ";
  }
  const ExposureStepOptions& step = faults.image.exposure_step;
  if (step.enabled()) {
    out << separator << "exposure_step gain " << step.gain << " from " << step.t_s << " s";
    separator = ", ";
  }
  const LensCoverOptions& cover = faults.image.lens_cover;
  if (cover.enabled()) {
    out << separator << "lens_cover " << cover.start_s << "-" << cover.end_s() << " s";
    separator = ", ";
  }
  const DropoutOptions& d = faults.dropouts;
  if (d.Any()) {
    out << separator << "dropouts (" << d.camera_gaps.size() << " camera, " << d.imu_gaps.size() << " imu0, "
        << d.orientation_gaps.size() << " orient0 gaps; camera_drop_fraction " << d.camera_drop_fraction << ")";
  }
  return out.str();
}

}  // namespace mimic::tools::simulate
