#pragma once
// A recorded (or simulated) session in the ASL/EuRoC layout plus mimic's additions; see
// core/dataset_layout.h for the files and docs/design.md "Data on disk" for their formats.
// Images are referenced, not decoded: LoadCameraFrame reads one when it is needed.

#include <optional>
#include <string>
#include <vector>

#include "core/camera_calibration.h"
#include "core/camera_frame_ref.h"
#include "core/markers.h"
#include "core/samples.h"
#include "core/sensor_calibration.h"
#include "core/sensor_ranges.h"
#include "core/trajectory.h"

namespace mimic::core {

struct Dataset {
  std::string root;  // the folder holding mav0/

  CameraCalibration camera;
  std::vector<CameraFrameRef> frames;  // strictly increasing t_ns

  InertialCalibration inertial_calibration;
  std::vector<InertialSample> inertial;  // strictly increasing t_ns

  // Set when the dataset has mav0/orient0; where missing, an AHRS on imu0 stands in.
  std::optional<OrientationCalibration> orientation_calibration;
  std::vector<OrientationSample> orientation;  // strictly increasing t_ns

  // The pose of the body (EuRoC: the IMU) in the ground-truth frame; empty when absent.
  std::vector<EurocGroundTruthSample> ground_truth;

  std::vector<MarkerEvent> marker_events;  // empty when markers.csv is absent
  MarkerMap markers;                       // empty when markers.yaml is absent

  bool has_orientation() const { return orientation_calibration.has_value(); }
  bool has_ground_truth() const { return !ground_truth.empty(); }
  // The calibration's resolution, what every frame must have (empty when unknown).
  cv::Size image_size() const { return cv::Size(camera.width_px, camera.height_px); }
};

// What a reader of the dataset accepts.
struct DatasetReadOptions {
  SensorRanges ranges;  // of the inertial readings (the config's sensor_ranges:)
  // A run that uses no inertial sensor (mimic_teleop --no-inertial) accepts an imu0 and orient0
  // without samples; otherwise a sensor file without samples is an error, not a silent run
  // without that sensor.
  bool inertial_may_be_empty = false;
};

// Loads every table of the dataset in `dir` (images stay on disk). Throws core::Error naming
// the file (and line or key): a missing folder or required file (cam0 and imu0 with their
// sensor.yaml), a bad row or value, an inertial reading outside options.ranges, timestamps that
// do not increase strictly, an image name that does not match its timestamp or an image that
// is missing, a cam0/data.csv without frames, an imu0 or orient0/data.csv without samples
// (unless options.inertial_may_be_empty), an orient0/data.csv without its sensor.yaml, a marker
// event whose id markers.yaml does not list.
Dataset LoadDataset(const std::string& dir, const DatasetReadOptions& options = {});

}  // namespace mimic::core
