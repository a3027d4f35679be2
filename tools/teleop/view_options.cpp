#include "tools/teleop/view_options.h"

#include <cmath>

#include "core/error.h"

namespace mimic::tools {

namespace {

[[noreturn]] void FailOption(const std::string& name, const std::string& message) {
  throw core::Error("view." + name + ": " + message);
}

void RequirePositive(const std::string& name, double value) {
  if (!(std::isfinite(value) && value > 0.0)) FailOption(name, "must be a positive number");
}

void RequireAtLeast(const std::string& name, double value, double lo) {
  if (!(std::isfinite(value) && value >= lo)) {
    FailOption(name, "must be at least " + std::to_string(lo));
  }
}

}  // namespace

void Validate(const OperatorViewOptions& o) {
  RequirePositive("video_fps", o.video_fps);
  if (o.video_fourcc.size() != 4) FailOption("video_fourcc", "must be 4 characters, e.g. MJPG or XVID");
  RequireAtLeast("snapshot_every_frames", o.snapshot_every_frames, 1);
  if (o.snapshot_png_compression < 0 || o.snapshot_png_compression > 9) {
    FailOption("snapshot_png_compression", "must be in 0..9");
  }
  RequireAtLeast("window_wait_ms", o.window_wait_ms, 1);
  RequirePositive("image_scale", o.image_scale);
  RequirePositive("sigma_scale", o.sigma_scale);
  RequireAtLeast("feature_radius_px", o.feature_radius_px, 1);
  RequireAtLeast("line_thickness_px", o.line_thickness_px, 1);
  RequirePositive("max_ellipse_axis_px", o.max_ellipse_axis_px);
  if (!(std::isfinite(o.map_x_min_m) && std::isfinite(o.map_x_max_m) && o.map_x_min_m < o.map_x_max_m)) {
    FailOption("map_x_min_m", "map_x_min_m < map_x_max_m required, both finite");
  }
  if (!(std::isfinite(o.map_z_min_m) && std::isfinite(o.map_z_max_m) && o.map_z_min_m < o.map_z_max_m)) {
    FailOption("map_z_min_m", "map_z_min_m < map_z_max_m required, both finite");
  }
  RequireAtLeast("map_grid_step_m", o.map_grid_step_m, 0.0);
  RequireAtLeast("heading_length_m", o.heading_length_m, 0.0);
  RequireAtLeast("axis_length_m", o.axis_length_m, 0.0);
  RequireAtLeast("map_point_radius_px", o.map_point_radius_px, 1);
  RequireAtLeast("robot_marker_px", o.robot_marker_px, 1);
  RequirePositive("font_scale", o.font_scale);
  if (o.sink == ViewSink::kHeadless && o.video_file.empty() && o.snapshot_dir.empty()) {
    FailOption("sink", "headless needs video_file or snapshot_dir (or both)");
  }
  if (o.sink == ViewSink::kWindow && o.window_name.empty()) {
    FailOption("window_name", "must not be empty");
  }
}

OperatorViewOptions LoadOperatorViewOptions(const core::ConfigNode& node) {
  OperatorViewOptions o;
  const std::string sink = node.GetString("sink", "none", {"none", "window", "headless"});
  o.sink = sink == "window" ? ViewSink::kWindow
                            : sink == "headless" ? ViewSink::kHeadless : ViewSink::kNone;
  o.video_file = node.GetString("video_file", o.video_file);
  o.video_fps = node.GetDouble("video_fps", o.video_fps, core::Range::Positive());
  o.video_fourcc = node.GetString("video_fourcc", o.video_fourcc);
  o.snapshot_dir = node.GetString("snapshot_dir", o.snapshot_dir);
  o.snapshot_every_frames = node.GetInt("snapshot_every_frames", o.snapshot_every_frames, core::Range::AtLeast(1));
  o.snapshot_png_compression =
      node.GetInt("snapshot_png_compression", o.snapshot_png_compression, core::Range::Between(0, 9));
  o.window_name = node.GetString("window_name", o.window_name);
  o.window_wait_ms = node.GetInt("window_wait_ms", o.window_wait_ms, core::Range::AtLeast(1));
  o.image_scale = node.GetDouble("image_scale", o.image_scale, core::Range::Positive());
  o.sigma_scale = node.GetDouble("sigma_scale", o.sigma_scale, core::Range::Positive());
  o.feature_radius_px = node.GetInt("feature_radius_px", o.feature_radius_px, core::Range::AtLeast(1));
  o.line_thickness_px = node.GetInt("line_thickness_px", o.line_thickness_px, core::Range::AtLeast(1));
  o.max_ellipse_axis_px = node.GetDouble("max_ellipse_axis_px", o.max_ellipse_axis_px, core::Range::Positive());
  o.map_x_min_m = node.GetDouble("map_x_min_m", o.map_x_min_m);
  o.map_x_max_m = node.GetDouble("map_x_max_m", o.map_x_max_m);
  o.map_z_min_m = node.GetDouble("map_z_min_m", o.map_z_min_m);
  o.map_z_max_m = node.GetDouble("map_z_max_m", o.map_z_max_m);
  o.map_grid_step_m = node.GetDouble("map_grid_step_m", o.map_grid_step_m, core::Range::AtLeast(0.0));
  o.heading_length_m = node.GetDouble("heading_length_m", o.heading_length_m, core::Range::AtLeast(0.0));
  o.axis_length_m = node.GetDouble("axis_length_m", o.axis_length_m, core::Range::AtLeast(0.0));
  o.map_point_radius_px = node.GetInt("map_point_radius_px", o.map_point_radius_px, core::Range::AtLeast(1));
  o.robot_marker_px = node.GetInt("robot_marker_px", o.robot_marker_px, core::Range::AtLeast(1));
  o.draw_text = node.GetBool("draw_text", o.draw_text);
  o.font_scale = node.GetDouble("font_scale", o.font_scale, core::Range::Positive());
  try {
    Validate(o);
  } catch (const core::Error& e) {
    throw core::Error(node.file() + ": " + e.what());
  }
  return o;
}

}  // namespace mimic::tools
