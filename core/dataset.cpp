#include "core/dataset.h"

#include <filesystem>

#include "core/config.h"
#include "core/dataset_layout.h"
#include "core/error.h"
#include "core/sensor_csv.h"

namespace mimic::core {

namespace {

namespace fs = std::filesystem;

bool IsFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

void RequireFile(const std::string& path) {
  if (!IsFile(path)) ThrowFileError(path, "required file is missing");
}

void RequireDirectory(const std::string& path, const std::string& message) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) ThrowFileError(path, message);
}

void CheckMarkerEvents(const DatasetLayout& layout, const Dataset& dataset) {
  if (!IsFile(layout.MarkerMapYaml())) return;  // positions unknown: nothing to check against
  for (const MarkerEvent& event : dataset.marker_events) {
    if (dataset.markers.FindMarker(event.marker_id) == nullptr) {
      ThrowFileError(layout.MarkerEventsCsv(), "marker id " + std::to_string(event.marker_id) +
                                                   " (event at t=" + std::to_string(event.t_ns) +
                                                   " ns) is not listed in " +
                                                   layout.MarkerMapYaml());
    }
  }
}

// A sensor file that parsed to no rows: the sensor would silently be missing from the run.
void RequireRows(bool empty, const std::string& path, const std::string& what) {
  if (empty) ThrowFileError(path, "no " + what + " (the file has no data rows)");
}

}  // namespace

Dataset LoadDataset(const std::string& dir, const DatasetReadOptions& options) {
  RequireDirectory(dir, "dataset folder not found");
  const DatasetLayout layout(dir);
  RequireDirectory(layout.BodyDir(), "not an ASL/EuRoC dataset: folder mav0 is missing");

  Dataset dataset;
  dataset.root = dir;

  RequireFile(layout.CameraYaml());
  dataset.camera = LoadCameraCalibration(ConfigFile::Open(layout.CameraYaml()).Root());
  RequireFile(layout.CameraCsv());
  dataset.frames = ReadCameraIndex(layout.CameraCsv(), layout.CameraImageDir());
  RequireRows(dataset.frames.empty(), layout.CameraCsv(), "camera frames");

  RequireFile(layout.InertialYaml());
  dataset.inertial_calibration =
      LoadInertialCalibration(ConfigFile::Open(layout.InertialYaml()).Root());
  RequireFile(layout.InertialCsv());
  dataset.inertial = ReadInertialCsv(layout.InertialCsv(), options.ranges);
  if (!options.inertial_may_be_empty) {
    RequireRows(dataset.inertial.empty(), layout.InertialCsv(), "inertial samples");
  }

  if (IsFile(layout.OrientationCsv())) {
    if (!IsFile(layout.OrientationYaml())) {
      ThrowFileError(layout.OrientationYaml(),
                     "required with " + layout.OrientationCsv() + ", but missing");
    }
    dataset.orientation_calibration =
        LoadOrientationCalibration(ConfigFile::Open(layout.OrientationYaml()).Root());
    dataset.orientation = ReadOrientationCsv(layout.OrientationCsv());
    if (!options.inertial_may_be_empty) {
      RequireRows(dataset.orientation.empty(), layout.OrientationCsv(), "orientation samples");
    }
  }

  if (IsFile(layout.GroundTruthCsv()))
    dataset.ground_truth = ReadEurocGroundTruth(layout.GroundTruthCsv());

  if (IsFile(layout.MarkerMapYaml())) dataset.markers = LoadMarkerMap(layout.MarkerMapYaml());
  if (IsFile(layout.MarkerEventsCsv()))
    dataset.marker_events = ReadMarkerEvents(layout.MarkerEventsCsv());
  CheckMarkerEvents(layout, dataset);
  return dataset;
}

}  // namespace mimic::core
