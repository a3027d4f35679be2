#include "tools/common/dataset_input.h"

#include <filesystem>

#include "core/dataset_layout.h"
#include "core/error.h"
#include "core/image_folder.h"

namespace mimic::tools {

namespace fs = std::filesystem;

core::Dataset LoadInputDataset(const std::string& dir, const AppConfig& config) {
  if (fs::is_directory(core::DatasetLayout(dir).BodyDir())) {
    core::DatasetReadOptions read;
    read.ranges = config.sensor_ranges;
    const backend::SensorSwitches& sensors = config.filter.sensors;
    read.inertial_may_be_empty =
        !(sensors.use_orientation || sensors.use_accelerometer || sensors.use_gyroscope);
    return core::LoadDataset(dir, read);
  }
  if (!fs::is_directory(dir)) core::ThrowFileError(dir, "no such dataset folder");
  if (!config.camera) {
    core::ThrowFileError(dir, "has no mav0/; an image folder needs the camera: section in " +
                                  config.file);
  }
  if (!(config.camera->rate_hz > 0.0)) {
    core::ThrowFileError(config.file, "camera.rate_hz: an image folder (" + dir +
                                          ") needs the frame rate, > 0 Hz");
  }
  const fs::path frames_dir = fs::path(dir) / "frames";
  const std::string image_dir = fs::is_directory(frames_dir) ? frames_dir.string() : dir;
  const core::ImageFolder folder = core::LoadImageFolder(image_dir, config.camera->rate_hz);
  core::Dataset dataset;
  dataset.root = dir;
  dataset.camera = *config.camera;
  dataset.frames = folder.frames;
  return dataset;
}

}  // namespace mimic::tools
