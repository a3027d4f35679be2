#pragma once
// Deliberate faults, read from the scenario's optional `faults:` section (docs/simulator.md):
// calibration faults (below) and fault scenes — a moving occluder (occluder_options.h), a
// light change, a camera gain step and a covered lens (image_faults.h), and dropped data
// (dropouts.h), each in its own subsection and module.
//
// Calibration faults: the scene is rendered and the sensors are sampled as they physically
// are, but the dataset records the nominal (wrong) calibration, so that a filter reading the
// dataset runs with an error that is not in its config: the input for testing the smoother's
// consistency monitor (issue #7).
//
// - camera_focal_scale: frames are rendered with the scenario's camera.intrinsics; the
//   dataset's cam0/sensor.yaml gets fu and fv multiplied by the scale (cu, cv and the
//   distortion unchanged).
// - orientation mount error: the inertial unit S (orientation sensor and IMU, one physical
//   sensor) is really mounted at q_IS_true = q_IS (x) q(e), e a rotation vector in the nominal
//   S; orient0 and imu0 are sampled with q_IS_true, their sensor.yaml T_BS stay the nominal q_IS.
// - camera stamp offset: cam0's stamps (data.csv, the file names, markers.csv) are written
//   late by camera_stamp_offset_s + camera_stamp_drift_s_per_s · t (t the exposure time): a
//   camera stamped on arrival, with its latency, and a clock that drifts. The frames are
//   rendered at their true exposure; imu0, orient0 and the ground truth keep the true clock.
//   A filter that takes the stamps as exposure times then sees the frames too late; one that
//   estimates the time offset should find t_d = −(offset + drift · t).
// Ground truth is unaffected: it is the true pose of I.

#include <Eigen/Core>
#include <string>

#include "core/camera_calibration.h"
#include "core/config.h"
#include "core/time.h"
#include "tools/simulate/dropouts.h"
#include "tools/simulate/image_faults.h"
#include "tools/simulate/occluder_options.h"
#include "tools/simulate/sensor_options.h"

namespace mimic::tools::simulate {

struct FaultOptions {
  // Factor on the recorded fu, fv; 1 records the true focal length.
  double camera_focal_scale = 1.0;
  // Rotation vector e of the true mounting relative to the nominal one, in the nominal S [rad].
  Eigen::Vector3d orientation_mount_error_S_rad = Eigen::Vector3d::Zero();
  // cam0's stamps are late by offset + drift · t [s]; 0, 0: stamped at the exposure.
  double camera_stamp_offset_s = 0.0;
  double camera_stamp_drift_s_per_s = 0.0;

  // The fault scenes (`occluder`, `light_change`, `exposure_step`, `lens_cover`, `dropouts`).
  OccluderOptions occluder;
  ImageFaultOptions image;
  DropoutOptions dropouts;

  // True when a calibration fault is injected, a fault scene is, or either (the defaults
  // inject none).
  bool AnyCalibration() const;
  bool AnyScene() const;
  bool Any() const { return AnyCalibration() || AnyScene(); }
};

// Reads the `faults:` section; throws core::Error naming the file and key for an unknown key,
// a wrong type, a non-finite value or one out of range (scale outside (0.5, 2), a mount error
// of 30 deg or more).
FaultOptions LoadFaultOptions(const core::ConfigNode& node);

// The camera calibration the dataset records: `camera` with fu and fv scaled.
core::CameraCalibration RecordedCameraCalibration(const core::CameraCalibration& camera,
                                                  const FaultOptions& faults);

// The inertial unit as physically mounted, which the samples come from: `nominal` with
// q_IS replaced by q_IS (x) q(e).
InertialUnitOptions MountedInertialUnit(const InertialUnitOptions& nominal, const FaultOptions& faults);

// The stamp cam0 records for a frame exposed at t_ns (the true stamp without the fault).
core::Timestamp_ns RecordedCameraStamp_ns(core::Timestamp_ns t_ns, const FaultOptions& faults);

// One line for the log, e.g. "camera_focal_scale 1.05, orientation_mount_error_deg [0, 0, 3]".
std::string DescribeFaults(const FaultOptions& faults);

// One line for the log naming the fault scenes that are on, e.g. "occluder (2 waypoints,
// 5-10 s), light_change to 0.4 at 5 s".
std::string DescribeSceneFaults(const FaultOptions& faults);

}  // namespace mimic::tools::simulate
