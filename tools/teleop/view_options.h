#pragma once
// The operator's view's options (tools/teleop/operator_view.h draws with them): the config's
// `view:` section, which mimic_teleop reads (teleop_config.h; configs/paper.yaml documents
// every key).

#include <string>

#include "core/config.h"

namespace mimic::tools {

enum class ViewSink {
  kNone,      // render only (benchmarks, tests)
  kWindow,    // a cv::imshow window (needs a display)
  kHeadless,  // video_file and/or snapshot_dir
};

struct OperatorViewOptions {
  ViewSink sink = ViewSink::kNone;

  // Headless outputs. At least one of them must be set for kHeadless.
  std::string video_file;         // an AVI, e.g. RUN/operator.avi; empty: no video
  double video_fps = 30.0;        // frame rate written into the video [Hz]
  // The codec: "MJPG" (OpenCV's own encoder, no FFmpeg needed) or another FourCC FFmpeg
  // encodes, e.g. "XVID" (about 4x cheaper per frame here; bench_operator_view).
  std::string video_fourcc = "MJPG";
  std::string snapshot_dir;       // PNG snapshots go here (created if missing); empty: none
  int snapshot_every_frames = 100;  // a snapshot of every N-th frame (the first included)
  int snapshot_png_compression = 1;  // 0..9 (cv::IMWRITE_PNG_COMPRESSION); 1 is fast

  // Window.
  std::string window_name = "mimic operator view";
  int window_wait_ms = 1;  // cv::waitKey per frame, lets the window repaint [ms]

  // Camera panel.
  double image_scale = 2.0;  // display pixels per camera pixel (nearest neighbour)
  double sigma_scale = 3.0;  // the ellipses' extent, in standard deviations
  int feature_radius_px = 3;   // filled dot at a feature's pixel [display px]
  int line_thickness_px = 1;   // ellipses, trajectory, axes [display px]
  double max_ellipse_axis_px = 4000.0;  // longer semi-axes are clipped to this [display px]

  // Map panel: the part of the (x^W, z^W) plane shown [m]. Its height in pixels is the
  // camera panel's; its width follows from the equal scale.
  double map_x_min_m = -4.0;
  double map_x_max_m = 4.0;
  double map_z_min_m = -3.0;
  double map_z_max_m = 4.0;
  double map_grid_step_m = 1.0;  // grid lines every this many metres (0: no grid)
  double heading_length_m = 0.4;  // the interface's heading arrow
  double axis_length_m = 1.0;     // W's x and z axes drawn from the origin
  int map_point_radius_px = 3;
  int robot_marker_px = 7;        // half side of the robot's square marker

  bool draw_text = true;       // the status lines (time, position, counts)
  double font_scale = 0.45;
};

// Throws core::Error naming the option ("view.NAME: ...") when a value is out of range or the
// sink's outputs are inconsistent (kHeadless without video_file and snapshot_dir).
void Validate(const OperatorViewOptions& options);

// Reads the `view:` section of a config (keys as the fields above, plus `sink: none | window
// | headless`), validates it; throws core::Error naming the file and key.
OperatorViewOptions LoadOperatorViewOptions(const core::ConfigNode& node);

}  // namespace mimic::tools
