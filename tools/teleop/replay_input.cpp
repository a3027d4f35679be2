// SensorInput's replay side: a dataset as a time-ordered stream, paced with --realtime.

#include <glog/logging.h>

#include "core/ahrs.h"
#include "core/dataset.h"
#include "core/error.h"
#include "tools/common/dataset_input.h"
#include "tools/teleop/sensor_input.h"

namespace mimic::tools::teleop {

// The replayed dataset as a stream (the AHRS standing in where it has no orient0).
void SensorInput::OpenDataset(const TeleopConfig& config, const std::atomic<bool>* stop) {
  const TeleopOptions& flags = config.flags;
  const backend::SensorSwitches& sensors = config.app.filter.sensors;
  core::Dataset dataset = LoadInputDataset(flags.dataset_dir, config.app);
  camera_ = config.app.camera ? *config.app.camera : dataset.camera;
  orientation_source_ = dataset.has_orientation() ? "orient0" : "none";
  if (config.need_orientation && !dataset.has_orientation()) {
    if (dataset.inertial.empty()) {
      core::ThrowFileError(flags.dataset_dir, "no mav0/orient0 and no imu0 samples to run the AHRS on");
    }
    dataset.orientation = core::RunAhrs(dataset.inertial, config.app.ahrs);
    orientation_source_ = "ahrs";
    LOG(INFO) << "no orient0: AHRS on imu0 stands in (" << dataset.orientation.size() << " samples)";
  }
  core::SensorStreamOptions stream_options;
  stream_options.include_orientation = config.need_orientation;
  stream_options.include_inertial = sensors.use_accelerometer || sensors.use_gyroscope;
  inertial_calibration_ = dataset.inertial_calibration;
  if (config.need_orientation) {
    orientation_calibration_ = dataset.orientation_calibration.value_or(core::OrientationCalibration{});
  }
  expected_frames_ = static_cast<std::int64_t>(dataset.frames.size());
  description_ = flags.dataset_dir;
  if (flags.replay_timing == ReplayTiming::kRecorded) {
    if (orientation_source_ == "ahrs") {
      core::ThrowFileError(flags.dataset_dir, "--replay_timing recorded: no mav0/orient0, but the config reads "
                                              "the orientation sensor (a recording has it when its run did)");
    }
    try {
      recorded_ = std::make_unique<RecordedSource>(dataset, stream_options.include_orientation,
                                                   stream_options.include_inertial);
    } catch (const core::Error& e) {
      throw core::Error(std::string("--replay_timing recorded: ") + e.what());
    }
    if (recorded_->sequence_gaps() > 0) {
      LOG(WARNING) << flags.dataset_dir << ": " << recorded_->sequence_gaps()
                   << " samples are missing from the recorded order; the replay is not exact there";
    }
    source_ = recorded_.get();
    return;
  }
  stream_.emplace(core::SensorStream::FromDataset(dataset, stream_options));
  source_ = &*stream_;
  if (flags.realtime) {
    PacingOptions pacing;
    pacing.camera_delay_s = flags.replay_camera_delay_s;
    paced_ = std::make_unique<PacedSource>(&*stream_, stop, pacing);
    source_ = paced_.get();
  }
}

}  // namespace mimic::tools::teleop
