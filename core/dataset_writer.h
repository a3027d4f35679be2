#pragma once
// Writes a dataset that LoadDataset and EuRoC tools read back (core/dataset_layout.h).
//
// Built for a simulator that renders frame by frame: each camera frame is encoded to PNG as
// soon as it is added (so no image is held in memory), the tables are kept (they are small)
// and Finish() writes every CSV and YAML file, each atomically. Until Finish() returns, the
// folder is not a loadable dataset (cam0/data.csv is missing), so a crashed run cannot be
// mistaken for a complete one.

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/dataset_layout.h"

namespace mimic::core {

class DatasetWriter {
 public:
  // Creates DIR/mav0/cam0/data and the other sensor folders. Throws core::Error naming the
  // folder when it cannot be created. Existing files of the same names are overwritten.
  explicit DatasetWriter(const std::string& dir);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  const DatasetLayout& layout() const { return layout_; }

  // Required before Finish(): the camera and the inertial unit.
  void SetCameraCalibration(const CameraCalibration& calib);
  void SetInertialCalibration(const InertialCalibration& calib);
  // Optional: with it, mav0/orient0 is written (even without samples).
  void SetOrientationCalibration(const OrientationCalibration& calib);
  // Optional: with it, markers.yaml is written.
  void SetMarkers(const MarkerMap& markers);

  // Each stream's timestamps must increase strictly; a sample out of order, a non-finite
  // value or (for frames) an image that is not 8-bit grey or has another size than the
  // calibration (or than the first frame) throws core::Error naming the file it belongs to.
  // The frame is written to cam0/data/<t_ns>.png at once; the returned reference points to it.
  CameraFrameRef AddCameraFrame(Timestamp_ns t_ns, const cv::Mat& image_grey);
  void AddInertial(const InertialSample& sample);
  void AddOrientation(const OrientationSample& sample);
  void AddGroundTruth(const EurocGroundTruthSample& sample);
  void AddMarkerEvent(const MarkerEvent& event);

  // Writes cam0/imu0 (and, where given, orient0, ground truth, markers) tables and sensor.yaml
  // files. Throws core::Error when a required calibration is missing, a marker event names
  // a marker SetMarkers did not list, or a file cannot be written. Nothing can be added after.
  void Finish();

 private:
  void RequireOpen(const std::string& file) const;  // throws once Finish() has run

  DatasetLayout layout_;
  bool finished_ = false;
  std::optional<CameraCalibration> camera_;
  std::optional<InertialCalibration> inertial_calibration_;
  std::optional<OrientationCalibration> orientation_calibration_;
  std::optional<MarkerMap> markers_;
  cv::Size frame_size_;  // of the first frame; every frame must match it
  std::vector<CameraFrameRef> frames_;
  std::vector<InertialSample> inertial_;
  std::vector<OrientationSample> orientation_;
  std::vector<EurocGroundTruthSample> ground_truth_;
  std::vector<MarkerEvent> marker_events_;
};

// The image of a frame to write; by default the frame's file, decoded grey.
using FrameImageProvider = std::function<cv::Mat(const CameraFrameRef&)>;

// Writes `dataset` (its tables and calibrations) to `dir`, each frame's image taken from
// `image_of` (e.g. to copy or re-render the frames of another dataset).
void WriteDataset(const Dataset& dataset, const std::string& dir,
                  const FrameImageProvider& image_of = nullptr);

}  // namespace mimic::core
