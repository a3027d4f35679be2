// SensorInput's live side: a camera (cv::VideoCapture) and an inertial line stream (UDP or a
// serial line) merged into one time-ordered source (docs/live-sources.md).

#include <glog/logging.h>

#include <filesystem>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "tools/teleop/inertial_line_source.h"
#include "tools/teleop/live_camera_source.h"
#include "tools/teleop/sensor_input.h"

namespace mimic::tools::teleop {

namespace {

namespace fs = std::filesystem;

// The live camera's calibration: --camera_yaml when given, else the config's `camera:`.
core::CameraCalibration LiveCameraCalibration(const TeleopOptions& flags, const AppConfig& config) {
  if (!flags.camera_yaml.empty()) {
    if (!fs::is_regular_file(flags.camera_yaml)) {
      throw core::Error("--camera_yaml " + flags.camera_yaml + ": no such file");
    }
    try {
      return core::LoadCameraCalibration(core::ConfigFile::Open(flags.camera_yaml).Root());
    } catch (const core::Error& e) {
      throw core::Error("--camera_yaml " + flags.camera_yaml + ": " + e.what());
    }
  }
  if (config.camera) return *config.camera;
  throw core::Error("--camera " + flags.camera + ": no calibration for it; give --camera_yaml FILE " +
                    "(a EuRoC cam0/sensor.yaml) or a camera: section in " + config.file);
}

// The live source as the loop's source: waits in slices, so that a stop request (a signal)
// ends a wait for data that does not come.
class LiveLoopSource final : public core::SensorSource {
 public:
  LiveLoopSource(LiveSensorSource* live, const std::atomic<bool>* stop) : live_(live), stop_(stop) {}
  bool Next(core::SensorSample* out) override {
    while (true) {
      switch (live_->NextFor(out, kLiveStopPoll_s)) {
        case LiveSensorSource::Poll::kSample: return true;
        case LiveSensorSource::Poll::kEnd: return false;
        case LiveSensorSource::Poll::kTimeout: break;
      }
      if (stop_ != nullptr && stop_->load()) return false;
    }
  }

 private:
  // How often a wait for the next live sample looks at the stop flag [s].
  static constexpr double kLiveStopPoll_s = 0.05;
  LiveSensorSource* live_;
  const std::atomic<bool>* stop_;
};

std::unique_ptr<LiveProducer> OpenCamera(const TeleopOptions& flags, const core::CameraCalibration& camera) {
  LiveCameraOptions options;
  options.source = flags.camera;
  options.latency_s = flags.camera_latency_s;
  options.timestamps = flags.live_timestamps;
  try {
    return std::make_unique<LiveCameraProducer>(options, cv::Size(camera.width_px, camera.height_px));
  } catch (const core::Error& e) {
    throw core::Error(std::string("--camera: ") + e.what());
  }
}

std::unique_ptr<InertialLineProducer> OpenInertial(const TeleopOptions& flags, const AppConfig& config) {
  InertialLineOptions options;
  options.ranges = config.sensor_ranges;
  options.source = flags.imu;
  options.latency_s = flags.imu_latency_s;
  options.timestamps = flags.live_timestamps;
  try {
    return std::make_unique<InertialLineProducer>(options);
  } catch (const core::Error& e) {
    throw core::Error(std::string("--imu: ") + e.what());
  }
}

}  // namespace

void SensorInput::OpenLive(const TeleopConfig& config, const std::atomic<bool>* stop) {
  const TeleopOptions& flags = config.flags;
  if (config.need_orientation && flags.imu.empty()) {
    throw core::Error("--camera " + flags.camera + ": the config's inertial sensors are on; give --imu " +
                      "udp://HOST:PORT or a serial device (or --no-inertial for vision only)");
  }
  camera_ = LiveCameraCalibration(flags, config.app);
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(OpenCamera(flags, camera_));
  if (!flags.imu.empty()) {
    std::unique_ptr<InertialLineProducer> imu = OpenInertial(flags, config.app);
    udp_port_ = imu->bound_port();
    producers.push_back(std::move(imu));
  }
  LiveMergeOptions merge;
  // Arrival stamps: a video file (or a camera) starts with the inertial stream, so that both
  // begin at the same moment; sender stamps need no such hold (the merge orders by stamp).
  merge.start_camera_with_inertial = !flags.imu.empty() && flags.live_timestamps == LiveTimestamps::kArrival;
  live_ = std::make_unique<LiveSensorSource>(std::move(producers), merge);
  live_loop_ = std::make_unique<LiveLoopSource>(live_.get(), stop);
  source_ = live_loop_.get();
  orientation_source_ = flags.imu.empty() ? "none" : "live";
  live_sender_stamps_ = flags.live_timestamps == LiveTimestamps::kSender;
  // The live inertial unit's noise is not known here (the filter's is the config's).
  if (config.need_orientation) orientation_calibration_ = core::OrientationCalibration{};
  description_ = "camera " + flags.camera + (flags.imu.empty() ? "" : ", imu " + flags.imu);
  LOG(INFO) << "live: " << description_ << " (" << ToString(flags.live_timestamps) << " timestamps"
            << (udp_port_ > 0 ? ", UDP port " + std::to_string(udp_port_) : std::string()) << ")";
}

}  // namespace mimic::tools::teleop
