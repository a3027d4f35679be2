#pragma once
// The operator's view, in the style of the paper's Fig. 5: on the left the camera image with
// every feature predicted (or matched) inside it in its status colour (measured red, failed blue, not tried green, initializing
// yellow) and its 3σ innovation ellipse; on the right a top-down map of the (x^W, z^W) plane
// with the trajectory so far, the map points with their 3σ horizontal extents, the interface's
// pose and heading, and the robot's reported position.
//
// OperatorViewRenderer draws one canvas per camera frame (no I/O, no threads). OperatorView
// adds the sinks: a cv::imshow window, or headless an MJPG AVI video and PNG snapshots every
// N frames (each snapshot written under a temporary name and renamed; the video is written as
// NAME.partial.avi and renamed to NAME on Close). AsyncOperatorView runs an OperatorView on
// its own thread so the real-time path only hands a frame over (docs/teleop.md, "Operator
// view").
//
// Map panel: z^W up the page, x^W to the left (looking down on the floor with the screen at
// the top, x^W being the user's left), equal metres per pixel on both axes.

#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "backend/estimator.h"
#include "backend/frame_result.h"
#include "core/config.h"
#include "robot/command_policy.h"
#include "tools/teleop/view_options.h"

namespace cv {
class VideoWriter;
}

namespace mimic::tools::teleop {

// The options and their loader (the `view:` section of the config): tools/teleop/view_options.h.
using ::mimic::tools::LoadOperatorViewOptions;
using ::mimic::tools::OperatorViewOptions;
using ::mimic::tools::Validate;
using ::mimic::tools::ViewSink;

// Status colours (BGR), the paper's Fig. 5.
namespace view_colors {
inline const cv::Scalar kMeasured(0, 0, 255);       // red
inline const cv::Scalar kFailed(255, 0, 0);         // blue
inline const cv::Scalar kNotTried(0, 200, 0);       // green
inline const cv::Scalar kInitializing(0, 255, 255); // yellow
inline const cv::Scalar kRejected(0, 128, 255);     // orange: matched, rejected as an outlier
inline const cv::Scalar kTrajectory(255, 160, 0);
inline const cv::Scalar kInterface(255, 0, 255);
inline const cv::Scalar kRobot(0, 140, 255);  // orange
// Status text: amber for a doubtful estimate (the robot slows down), red for what stops it.
inline const cv::Scalar kDoubtful(0, 191, 255);  // amber
inline const cv::Scalar kFault(80, 80, 255);     // red, light enough to read on the dark map
}  // namespace view_colors
cv::Scalar StatusColor(backend::FeatureTrackStatus status);

// The status line for the robot layer's verdict on the estimate (what the policy does with it),
// e.g. "DOUBTFUL: robot slowed" in amber; none while tracking, which needs no warning.
struct HealthLine {
  std::string text;
  cv::Scalar color;
};
std::optional<HealthLine> HealthStatusLine(robot::EstimateHealth health);

// What one view frame shows. `image` is CV_8UC1 at the camera's resolution.
struct OperatorViewFrame {
  cv::Mat image;
  backend::FrameResult result;
  std::vector<backend::MapPointReport> map_points;  // Estimator::MapPoints()
  std::optional<Eigen::Vector3d> p_W_robot_m;       // the robot's reported position, in W
  // The verdict the command policy acted on for this frame (the caller copies FrameView::health).
  robot::EstimateHealth health = robot::EstimateHealth::kTracking;
};

class OperatorViewRenderer {
 public:
  // Throws core::Error (Validate) on bad options or an empty image size.
  OperatorViewRenderer(const OperatorViewOptions& options, cv::Size image_size);

  // Draws the frame and returns the canvas (valid until the next call). The trajectory and
  // the robot's path accumulate over calls. Throws core::Error when the image is not CV_8UC1
  // at image_size.
  const cv::Mat& Render(const cv::Mat& image, const backend::FrameResult& result,
                        const std::vector<backend::MapPointReport>& map_points,
                        const std::optional<Eigen::Vector3d>& p_W_robot_m,
                        robot::EstimateHealth health = robot::EstimateHealth::kTracking);
  const cv::Mat& Render(const OperatorViewFrame& frame) {
    return Render(frame.image, frame.result, frame.map_points, frame.p_W_robot_m, frame.health);
  }

  cv::Size canvas_size() const { return canvas_.size(); }
  // Where a camera pixel (OpenCV centres) and a W point's (x, z) land on the canvas.
  cv::Point2d ImageToCanvas(const Eigen::Vector2d& uv_px) const;
  cv::Point2d MapToCanvas(double x_W_m, double z_W_m) const;
  double map_px_per_m() const { return px_per_m_; }

 private:
  void DrawBackground();
  void DrawCameraPanel(const cv::Mat& image, const backend::FrameResult& result);
  void DrawMapPanel(const backend::FrameResult& result,
                    const std::vector<backend::MapPointReport>& map_points,
                    const std::optional<Eigen::Vector3d>& p_W_robot_m);
  // The map panel's parts: the paths so far (one new segment per frame), the map points with
  // their 3σ extents, and the robot's and the interface's markers.
  void ExtendPaths(const backend::FrameResult& result, const std::optional<Eigen::Vector3d>& p_W_robot_m);
  void DrawMapPoints(const backend::FrameResult& result,
                     const std::vector<backend::MapPointReport>& map_points, cv::Mat* panel);
  void DrawMarkers(const backend::FrameResult& result, const std::optional<Eigen::Vector3d>& p_W_robot_m,
                   cv::Mat* panel);
  void DrawText(const backend::FrameResult& result, const std::optional<Eigen::Vector3d>& p_W_robot_m,
                robot::EstimateHealth health);
  void DrawCovarianceEllipse(cv::Mat* target, const cv::Point2d& center_px,
                             const Eigen::Matrix2d& cov_px2, const cv::Scalar& bgr) const;

  OperatorViewOptions options_;
  cv::Size image_size_;
  cv::Size camera_panel_size_;
  cv::Rect camera_rect_;
  cv::Rect map_rect_;
  double px_per_m_ = 1.0;
  cv::Mat canvas_;
  cv::Mat map_layer_;  // grid, axes and the trajectory so far (drawn incrementally)
  cv::Mat grey_scaled_;
  std::optional<cv::Point2d> last_interface_px_;
  std::optional<cv::Point2d> last_robot_px_;
};

struct OperatorViewStats {
  std::int64_t frames = 0;
  std::int64_t snapshots = 0;
  std::int64_t dropped = 0;  // AsyncOperatorView: frames not shown because the view was busy
  double last_ms = 0.0;      // render + sinks of the last frame
  double total_ms = 0.0;
  double max_ms = 0.0;
};

class OperatorView {
 public:
  // Opens the sinks: creates snapshot_dir, opens the video (as NAME.partial.avi), checks that
  // a window can be shown. Throws core::Error naming the option and path when one cannot be.
  OperatorView(const OperatorViewOptions& options, cv::Size image_size);
  ~OperatorView();  // Close(), logging instead of throwing
  OperatorView(const OperatorView&) = delete;
  OperatorView& operator=(const OperatorView&) = delete;

  // Renders and hands the canvas to the sinks. Throws core::Error when a snapshot or the
  // video cannot be written.
  void Show(const OperatorViewFrame& frame);
  // Finishes the video and renames it into place. Idempotent. Throws core::Error on failure.
  void Close();

  // The window's 'q' or Esc was pressed.
  bool quit_requested() const { return quit_requested_; }
  const OperatorViewStats& stats() const { return stats_; }
  const OperatorViewRenderer& renderer() const { return renderer_; }

 private:
  OperatorViewOptions options_;
  OperatorViewRenderer renderer_;
  std::unique_ptr<cv::VideoWriter> video_;
  std::string video_partial_;
  bool closed_ = false;
  bool window_open_ = false;
  bool quit_requested_ = false;
  OperatorViewStats stats_;
};

// An OperatorView on its own thread. Submit never waits for rendering: it queues the frame
// and, when `capacity` frames are already waiting, drops the oldest (stats().dropped). The
// image is not copied (cv::Mat shares its buffer): do not write into it after Submit.
class AsyncOperatorView {
 public:
  // Opens the sinks on the caller's thread (so bad paths fail here), then starts the thread.
  AsyncOperatorView(const OperatorViewOptions& options, cv::Size image_size, int capacity = 4);
  ~AsyncOperatorView();  // Close(), logging instead of throwing

  // Rethrows (once) an error the thread met with an earlier frame.
  void Submit(OperatorViewFrame frame);
  // Shows the queued frames, stops the thread, closes the sinks; rethrows the thread's error.
  void Close();
  bool quit_requested() const;
  OperatorViewStats stats() const;

 private:
  void Run();

  std::unique_ptr<OperatorView> view_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<OperatorViewFrame> queue_;
  bool stopping_ = false;
  bool quit_requested_ = false;
  std::int64_t dropped_ = 0;
  OperatorViewStats stats_;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace mimic::tools::teleop
