#include "tools/teleop/live_camera_source.h"

#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "core/error.h"

namespace mimic::tools {

namespace fs = std::filesystem;

namespace {

bool IsDeviceIndex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string SizeText(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

void Validate(const LiveCameraOptions& o) {
  if (o.source.empty()) throw core::Error("camera.source: required (a device index, device path or video file)");
  if (!(std::isfinite(o.latency_s) && o.latency_s >= 0.0)) {
    throw core::Error("camera.latency_s: must be a finite number >= 0");
  }
}

std::vector<core::Timestamp_ns> ReadFrameTimestamps(const std::string& path) {
  std::ifstream in(path);
  if (!in) core::ThrowFileError(path, "cannot open the frame timestamps file");
  std::vector<core::Timestamp_ns> times;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string field = line.substr(0, line.find(','));
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(field.c_str(), &end, 10);
    if (field.empty() || end != field.c_str() + field.size() || errno != 0) {
      core::ThrowFileLineError(path, line_number, "expected a timestamp [ns] as the first field, got '" + field + "'");
    }
    if (!times.empty() && value <= times.back()) {
      core::ThrowFileLineError(path, line_number, "timestamps must increase strictly");
    }
    times.push_back(value);
  }
  if (times.empty()) core::ThrowFileError(path, "no timestamps");
  return times;
}

LiveCameraProducer::LiveCameraProducer(const LiveCameraOptions& options, cv::Size expected_size)
    : options_(options), expected_size_(expected_size) {
  Validate(options_);
  latency_ns_ = core::SecondsToNanoseconds(options_.latency_s);
  const std::string& source = options_.source;
  capture_ = std::make_unique<cv::VideoCapture>();
  if (IsDeviceIndex(source)) {
    capture_->open(std::atoi(source.c_str()), cv::CAP_ANY);
  } else {
    std::error_code ec;
    const fs::file_status status = fs::status(source, ec);
    if (ec || !fs::exists(status)) throw core::Error("camera " + source + ": no such device or file");
    is_file_ = fs::is_regular_file(status);
    capture_->open(source, is_file_ ? cv::CAP_ANY : cv::CAP_V4L2);
  }
  if (!capture_->isOpened()) {
    throw core::Error("camera " + source + ": cv::VideoCapture cannot open it" +
                      (is_file_ ? " (not a video OpenCV can decode?)" : " (not a camera?)"));
  }
  const cv::Size reported(static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_WIDTH)),
                          static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_HEIGHT)));
  if (!expected_size_.empty() && reported.width > 0 && reported.height > 0 && reported != expected_size_) {
    throw core::Error("camera " + source + ": frames are " + SizeText(reported) + ", the camera calibration says " +
                      SizeText(expected_size_));
  }
  fps_ = capture_->get(cv::CAP_PROP_FPS);
  if (options_.timestamps == LiveTimestamps::kSender) {
    if (!is_file_) throw core::Error("camera " + source + ": timestamps 'sender' needs a video file, not a device");
    std::string times_file = options_.timestamps_file;
    if (times_file.empty()) {
      const fs::path beside = fs::path(source).replace_extension(".timestamps.csv");
      if (fs::exists(beside)) times_file = beside.string();
    }
    if (!times_file.empty()) {
      file_times_ns_ = ReadFrameTimestamps(times_file);
      const double frames = capture_->get(cv::CAP_PROP_FRAME_COUNT);
      if (frames > 0 && static_cast<double>(file_times_ns_.size()) < frames) {
        core::ThrowFileError(times_file, "has " + std::to_string(file_times_ns_.size()) + " timestamps for the " +
                                             std::to_string(static_cast<long long>(frames)) + " frames of " + source);
      }
      LOG(INFO) << name() << ": frame timestamps from " << times_file;
    } else if (!(fps_ > 0.0)) {
      throw core::Error("camera " + source + ": no timestamps file and no frame rate in the video");
    }
  }
  if (is_file_ && options_.timestamps == LiveTimestamps::kArrival && options_.pace_file && !(fps_ > 0.0)) {
    throw core::Error("camera " + source + ": the video has no frame rate to pace it by");
  }
}

LiveCameraProducer::~LiveCameraProducer() = default;

bool LiveCameraProducer::ToGrey(const cv::Mat& frame, int index, cv::Mat* grey, std::string* error) const {
  const std::string where = "camera " + options_.source + ": frame " + std::to_string(index);
  if (frame.depth() != CV_8U) {
    *error = where + ": not 8-bit";
    return false;
  }
  switch (frame.channels()) {
    case 1: *grey = frame.clone(); break;
    case 3: cv::cvtColor(frame, *grey, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(frame, *grey, cv::COLOR_BGRA2GRAY); break;
    default:
      *error = where + ": " + std::to_string(frame.channels()) + " channels";
      return false;
  }
  if (!expected_size_.empty() && grey->size() != expected_size_) {
    *error = where + " is " + SizeText(grey->size()) + ", the camera calibration says " + SizeText(expected_size_);
    return false;
  }
  return true;
}

void LiveCameraProducer::Run(SampleSink* sink) {
  using Clock = std::chrono::steady_clock;
  const bool pace = is_file_ && options_.timestamps == LiveTimestamps::kArrival && options_.pace_file;
  Clock::time_point pace_start;
  cv::Mat frame;
  for (int index = 0; !sink->stopping(); ++index) {
    if (!capture_->read(frame) || frame.empty()) {
      if (!is_file_) sink->PushError("camera " + options_.source + ": the device stopped delivering frames");
      return;  // a file: its end
    }
    if (pace) {
      if (index == 0) pace_start = Clock::now();
      std::this_thread::sleep_until(pace_start + std::chrono::nanoseconds(core::SecondsToNanoseconds(index / fps_)));
    }
    const core::Timestamp_ns arrival_ns = sink->MarkArrival();
    core::CameraFrame out;
    if (options_.timestamps == LiveTimestamps::kArrival) {
      out.t_ns = arrival_ns - latency_ns_;
    } else if (!file_times_ns_.empty()) {
      if (index >= static_cast<int>(file_times_ns_.size())) {
        sink->PushError("camera " + options_.source + ": more frames than timestamps (" +
                        std::to_string(file_times_ns_.size()) + ")");
        return;
      }
      out.t_ns = file_times_ns_[index];
    } else {
      out.t_ns = options_.first_frame_ns + core::SecondsToNanoseconds(index / fps_);
    }
    std::string error;
    if (!ToGrey(frame, index, &out.image, &error)) {
      sink->PushError(error);
      return;
    }
    if (!sink->Push(std::move(out))) return;
    sink->Commit();
  }
}

}  // namespace mimic::tools
