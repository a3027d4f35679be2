#include "tools/teleop/operator_view.h"

#include <glog/logging.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "core/error.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

std::string PartialName(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + ".partial" + p.extension().string())).string();
}

bool HasDisplay() {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (display != nullptr && *display != '\0') || (wayland != nullptr && *wayland != '\0');
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Sinks

OperatorView::OperatorView(const OperatorViewOptions& options, cv::Size image_size)
    : options_(options), renderer_(options, image_size) {
  if (options_.sink == ViewSink::kWindow) {
    if (!HasDisplay()) {
      throw core::Error("view.sink: window needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set); "
                        "run headless instead");
    }
  }
  if (options_.sink != ViewSink::kHeadless) return;
  if (!options_.snapshot_dir.empty()) {
    std::error_code ec;
    fs::create_directories(options_.snapshot_dir, ec);
    if (ec || !fs::is_directory(options_.snapshot_dir)) {
      throw core::Error("view.snapshot_dir " + options_.snapshot_dir + ": cannot create the folder" +
                        (ec ? " (" + ec.message() + ")" : std::string()));
    }
  }
  if (!options_.video_file.empty()) {
    const fs::path parent = fs::path(options_.video_file).parent_path();
    if (!parent.empty() && !fs::is_directory(parent)) {
      throw core::Error("view.video_file " + options_.video_file + ": the folder " + parent.string() +
                        " does not exist");
    }
    video_partial_ = PartialName(options_.video_file);
    video_ = std::make_unique<cv::VideoWriter>();
    const std::string& c = options_.video_fourcc;
    const bool mjpg = c == "MJPG";
    bool opened = false;
    try {
      opened = video_->open(video_partial_, mjpg ? cv::CAP_OPENCV_MJPEG : cv::CAP_FFMPEG,
                            cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), options_.video_fps,
                            renderer_.canvas_size(), true);
    } catch (const cv::Exception&) {
      opened = false;
    }
    if (!opened) {
      video_.reset();
      throw core::Error("view.video_file " + options_.video_file + ": cannot open " + video_partial_ +
                        " for writing (" + c + " in AVI)");
    }
  }
}

OperatorView::~OperatorView() {
  try {
    Close();
  } catch (const std::exception& e) {
    LOG(ERROR) << "operator view: " << e.what();
  }
}

void OperatorView::Show(const OperatorViewFrame& frame) {
  if (closed_) throw core::Error("operator view: Show after Close");
  const Clock::time_point start = Clock::now();
  const cv::Mat& canvas = renderer_.Render(frame);
  if (options_.sink == ViewSink::kWindow) {
    // Created here, on the thread that shows it (GUI toolkits want one thread per window).
    if (!window_open_) {
      try {
        cv::namedWindow(options_.window_name, cv::WINDOW_AUTOSIZE);
      } catch (const cv::Exception& e) {
        throw core::Error("view.sink: window: cannot open '" + options_.window_name + "': " + e.what());
      }
      window_open_ = true;
    }
    cv::imshow(options_.window_name, canvas);
    const int key = cv::waitKey(options_.window_wait_ms);
    constexpr int kEscape = 27;
    if (key == 'q' || key == kEscape) quit_requested_ = true;
  } else if (options_.sink == ViewSink::kHeadless) {
    if (video_) video_->write(canvas);
    if (!options_.snapshot_dir.empty() && stats_.frames % options_.snapshot_every_frames == 0) {
      char name[64];
      std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(stats_.frames));
      const fs::path final_path = fs::path(options_.snapshot_dir) / name;
      const fs::path temp_path = fs::path(options_.snapshot_dir) / (std::string(".partial_") + name);
      const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, options_.snapshot_png_compression};
      bool written = false;
      try {
        written = cv::imwrite(temp_path.string(), canvas, params);
      } catch (const cv::Exception&) {
        written = false;
      }
      std::error_code ec;
      if (written) fs::rename(temp_path, final_path, ec);
      if (!written || ec) {
        fs::remove(temp_path, ec);
        throw core::Error("view.snapshot_dir " + options_.snapshot_dir + ": cannot write " + final_path.string());
      }
      ++stats_.snapshots;
    }
  }
  ++stats_.frames;
  stats_.last_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  stats_.total_ms += stats_.last_ms;
  stats_.max_ms = std::max(stats_.max_ms, stats_.last_ms);
}

void OperatorView::Close() {
  if (closed_) return;
  closed_ = true;
  if (window_open_) {
    try {
      cv::destroyWindow(options_.window_name);
    } catch (const cv::Exception&) {
      // The window may already be gone (closed by the user).
    }
  }
  if (video_) {
    video_->release();
    video_.reset();
    std::error_code ec;
    fs::rename(video_partial_, options_.video_file, ec);
    if (ec) {
      throw core::Error("view.video_file " + options_.video_file + ": cannot rename " + video_partial_ +
                        " into place: " + ec.message());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Async

AsyncOperatorView::AsyncOperatorView(const OperatorViewOptions& options, cv::Size image_size, int capacity)
    : view_(std::make_unique<OperatorView>(options, image_size)),
      capacity_(static_cast<std::size_t>(std::max(1, capacity))) {
  thread_ = std::thread([this] { Run(); });
}

AsyncOperatorView::~AsyncOperatorView() {
  try {
    Close();
  } catch (const std::exception& e) {
    LOG(ERROR) << "operator view: " << e.what();
  }
}

void AsyncOperatorView::Submit(OperatorViewFrame frame) {
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) {
      std::swap(error, error_);
    } else if (!stopping_) {
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(std::move(frame));
    }
  }
  wake_.notify_one();
  if (error) std::rethrow_exception(error);
}

void AsyncOperatorView::Run() {
  for (;;) {
    OperatorViewFrame frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything shown
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      view_->Show(frame);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    stats_ = view_->stats();
    quit_requested_ = view_->quit_requested();
  }
}

void AsyncOperatorView::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (view_) view_->Close();
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(error, error_);
  }
  if (error) std::rethrow_exception(error);
}

bool AsyncOperatorView::quit_requested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return quit_requested_;
}

OperatorViewStats AsyncOperatorView::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  OperatorViewStats s = stats_;
  s.dropped = dropped_;
  return s;
}

}  // namespace mimic::tools::teleop
