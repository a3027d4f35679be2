#pragma once
// Where each file of a dataset lives (docs/design.md, "Data on disk"): the ASL/EuRoC layout, so
// real EuRoC folders load unchanged, plus mimic's orientation sensor and floor markers.
//
//   ROOT/mav0/cam0/data.csv, cam0/data/<t_ns>.png, cam0/sensor.yaml     (required)
//   ROOT/mav0/imu0/data.csv, imu0/sensor.yaml                           (required)
//   ROOT/mav0/orient0/data.csv, orient0/sensor.yaml                     (optional)
//   ROOT/mav0/state_groundtruth_estimate0/data.csv                      (optional)
//   ROOT/markers.csv, ROOT/markers.yaml                                 (optional)

#include <string>
#include <utility>

namespace mimic::core {

class DatasetLayout {
 public:
  explicit DatasetLayout(std::string root) : root_(std::move(root)) {}

  const std::string& root() const { return root_; }
  std::string BodyDir() const;  // ROOT/mav0

  std::string CameraDir() const;
  std::string CameraCsv() const;
  std::string CameraImageDir() const;
  std::string CameraYaml() const;

  std::string InertialDir() const;
  std::string InertialCsv() const;
  std::string InertialYaml() const;

  std::string OrientationDir() const;
  std::string OrientationCsv() const;
  std::string OrientationYaml() const;

  std::string GroundTruthDir() const;
  std::string GroundTruthCsv() const;

  std::string MarkerEventsCsv() const;
  std::string MarkerMapYaml() const;

 private:
  std::string root_;
};

}  // namespace mimic::core
