#pragma once
// A live camera for LiveSensorSource: cv::VideoCapture on a device index ("0"), a device path
// ("/dev/video0") or a video file ("frames.avi"). Each frame becomes an 8-bit grey
// core::CameraFrame at the calibration's resolution (a frame of another size is an error
// naming the source), stamped at its arrival minus latency_s, or, with timestamps "sender",
// with the time the video's timestamps file gives it (docs/live-sources.md).

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/time.h"
#include "tools/teleop/live_source.h"

namespace cv {
class VideoCapture;
}

namespace mimic::tools {

struct LiveCameraOptions {
  std::string source;  // device index, device path or video file
  // Subtracted from the arrival time: exposure to delivery (USB, decoding) [s].
  double latency_s = 0.0;
  // kArrival: SteadyNow at arrival − latency. kSender: the timestamps file's value for the
  // frame (a file source only).
  LiveTimestamps timestamps = LiveTimestamps::kArrival;
  // kSender: a text file with one timestamp [ns] per frame, the first field of each line
  // ('#' comments; a cam0/data.csv works as is). Empty: the file beside the video named
  // NAME.timestamps.csv (frames.avi -> frames.timestamps.csv, what mimic_imu_send --video
  // writes) if it exists, otherwise first_frame_ns + index / (the video's frame rate).
  std::string timestamps_file;
  core::Timestamp_ns first_frame_ns = 0;  // kSender without a timestamps file
  // kArrival with a video file: deliver frames at the file's frame rate, as a camera would
  // (false: as fast as they decode, each stamped at its arrival).
  bool pace_file = true;
};
// Throws core::Error naming the option ("camera.NAME: ...").
void Validate(const LiveCameraOptions& options);

class LiveCameraProducer final : public LiveProducer {
 public:
  // Opens the source and reads its timestamps file. Throws core::Error naming the source: it
  // does not open, reports a frame size other than `expected_size`, kSender on a device, or a
  // bad timestamps file (naming its line).
  LiveCameraProducer(const LiveCameraOptions& options, cv::Size expected_size);
  ~LiveCameraProducer() override;

  std::string name() const override { return "camera " + options_.source; }
  LiveTimestamps timestamps() const override { return options_.timestamps; }
  core::Timestamp_ns latency_ns() const override { return latency_ns_; }
  bool is_camera() const override { return true; }
  bool block_when_full() const override { return is_file_; }
  void Run(SampleSink* sink) override;

  bool is_file() const { return is_file_; }
  double file_fps() const { return fps_; }

 private:
  // The grey frame at the expected size, or an error message naming the source and frame.
  bool ToGrey(const cv::Mat& frame, int index, cv::Mat* grey, std::string* error) const;

  LiveCameraOptions options_;
  cv::Size expected_size_;
  core::Timestamp_ns latency_ns_ = 0;
  std::unique_ptr<cv::VideoCapture> capture_;
  bool is_file_ = false;
  double fps_ = 0.0;
  std::vector<core::Timestamp_ns> file_times_ns_;  // kSender, from the timestamps file
};

// The frame timestamps of a timestamps file (see LiveCameraOptions::timestamps_file).
// Throws core::Error naming the file and line on a bad or non-increasing value.
std::vector<core::Timestamp_ns> ReadFrameTimestamps(const std::string& path);

}  // namespace mimic::tools
