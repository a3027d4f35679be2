#include "core/dataset_layout.h"

#include <filesystem>

namespace mimic::core {

namespace {
namespace fs = std::filesystem;

const char* const kBodyDir = "mav0";
const char* const kCameraDir = "cam0";
const char* const kInertialDir = "imu0";
const char* const kOrientationDir = "orient0";
const char* const kGroundTruthDir = "state_groundtruth_estimate0";
const char* const kDataCsv = "data.csv";
const char* const kImageDir = "data";
const char* const kSensorYaml = "sensor.yaml";
const char* const kMarkerEventsCsv = "markers.csv";
const char* const kMarkerMapYaml = "markers.yaml";

std::string Join(const std::string& dir, const char* name) {
  return (fs::path(dir) / name).string();
}
}  // namespace

std::string DatasetLayout::BodyDir() const { return Join(root_, kBodyDir); }

std::string DatasetLayout::CameraDir() const { return Join(BodyDir(), kCameraDir); }
std::string DatasetLayout::CameraCsv() const { return Join(CameraDir(), kDataCsv); }
std::string DatasetLayout::CameraImageDir() const { return Join(CameraDir(), kImageDir); }
std::string DatasetLayout::CameraYaml() const { return Join(CameraDir(), kSensorYaml); }

std::string DatasetLayout::InertialDir() const { return Join(BodyDir(), kInertialDir); }
std::string DatasetLayout::InertialCsv() const { return Join(InertialDir(), kDataCsv); }
std::string DatasetLayout::InertialYaml() const { return Join(InertialDir(), kSensorYaml); }

std::string DatasetLayout::OrientationDir() const { return Join(BodyDir(), kOrientationDir); }
std::string DatasetLayout::OrientationCsv() const { return Join(OrientationDir(), kDataCsv); }
std::string DatasetLayout::OrientationYaml() const { return Join(OrientationDir(), kSensorYaml); }

std::string DatasetLayout::GroundTruthDir() const { return Join(BodyDir(), kGroundTruthDir); }
std::string DatasetLayout::GroundTruthCsv() const { return Join(GroundTruthDir(), kDataCsv); }

std::string DatasetLayout::MarkerEventsCsv() const { return Join(root_, kMarkerEventsCsv); }
std::string DatasetLayout::MarkerMapYaml() const { return Join(root_, kMarkerMapYaml); }

}  // namespace mimic::core
