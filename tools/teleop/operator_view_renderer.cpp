// OperatorViewRenderer: the paper's Fig. 5 drawn onto one canvas per frame (no I/O, no
// threads); the sinks that show or write it are in operator_view.cpp.

#include "tools/teleop/operator_view.h"

#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "core/error.h"

namespace mimic::tools::teleop {

namespace {

// Fixed-point drawing: coordinates carry this many fractional bits (cv::circle & co.), so
// sub-pixel positions are drawn where they are rather than rounded to the pixel.
constexpr int kShiftBits = 4;
constexpr double kShiftScale = 1 << kShiftBits;

const cv::Scalar kMapBackground(30, 30, 30);
const cv::Scalar kGridColor(70, 70, 70);
const cv::Scalar kAxisColor(200, 200, 200);
const cv::Scalar kTextColor(240, 240, 240);
const cv::Scalar kTextShadow(0, 0, 0);
const cv::Scalar kKnownRing(255, 255, 255);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kTextMargin_px = 6;
constexpr double kTextLineSpacing = 1.6;  // line pitch in text heights
constexpr int kAxisLabelGap_px = 4;
constexpr double kArrowTipFraction = 0.25;  // arrow head length / arrow length
constexpr int kKnownRingExtra_px = 2;      // the known points' ring, outside the dot
// A camera pixel's centre is at integer (u, v); the image covers [-0.5, size - 0.5).
constexpr double kPixelEdge = -0.5;

cv::Point Fixed(const cv::Point2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x * kShiftScale)),
                   static_cast<int>(std::lround(p.y * kShiftScale)));
}

bool Finite(const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Drawing order: measured last, so that red is on top where features overlap.
int DrawRank(backend::FeatureTrackStatus status) {
  switch (status) {
    case backend::FeatureTrackStatus::kNotTried: return 0;
    case backend::FeatureTrackStatus::kFailed: return 1;
    case backend::FeatureTrackStatus::kRejected: return 1;
    case backend::FeatureTrackStatus::kInitializing: return 2;
    case backend::FeatureTrackStatus::kMeasured: return 3;
  }
  return 0;
}

}  // namespace

cv::Scalar StatusColor(backend::FeatureTrackStatus status) {
  switch (status) {
    case backend::FeatureTrackStatus::kMeasured: return view_colors::kMeasured;
    case backend::FeatureTrackStatus::kFailed: return view_colors::kFailed;
    case backend::FeatureTrackStatus::kRejected: return view_colors::kRejected;
    case backend::FeatureTrackStatus::kNotTried: return view_colors::kNotTried;
    case backend::FeatureTrackStatus::kInitializing: return view_colors::kInitializing;
  }
  return view_colors::kNotTried;
}

// ---------------------------------------------------------------------------------------------
// Renderer

OperatorViewRenderer::OperatorViewRenderer(const OperatorViewOptions& options, cv::Size image_size)
    : options_(options), image_size_(image_size) {
  Validate(options_);
  if (image_size.width <= 0 || image_size.height <= 0) {
    throw core::Error("operator view: the camera image size must be positive, got " +
                      std::to_string(image_size.width) + "x" + std::to_string(image_size.height));
  }
  camera_panel_size_ = cv::Size(static_cast<int>(std::lround(image_size.width * options_.image_scale)),
                                static_cast<int>(std::lround(image_size.height * options_.image_scale)));
  px_per_m_ = camera_panel_size_.height / (options_.map_z_max_m - options_.map_z_min_m);
  const int map_width_px =
      static_cast<int>(std::lround((options_.map_x_max_m - options_.map_x_min_m) * px_per_m_));
  camera_rect_ = cv::Rect(0, 0, camera_panel_size_.width, camera_panel_size_.height);
  map_rect_ = cv::Rect(camera_panel_size_.width, 0, map_width_px, camera_panel_size_.height);
  canvas_ = cv::Mat(camera_panel_size_.height, camera_panel_size_.width + map_width_px, CV_8UC3,
                    kMapBackground);
  DrawBackground();
}

cv::Point2d OperatorViewRenderer::ImageToCanvas(const Eigen::Vector2d& uv_px) const {
  // Nearest-neighbour scaling: camera pixel u covers display pixels [u s, (u + 1) s).
  return cv::Point2d(camera_rect_.x + (uv_px.x() + 0.5) * options_.image_scale - 0.5,
                     camera_rect_.y + (uv_px.y() + 0.5) * options_.image_scale - 0.5);
}

cv::Point2d OperatorViewRenderer::MapToCanvas(double x_W_m, double z_W_m) const {
  return cv::Point2d(map_rect_.x + (options_.map_x_max_m - x_W_m) * px_per_m_,
                     map_rect_.y + (options_.map_z_max_m - z_W_m) * px_per_m_);
}

void OperatorViewRenderer::DrawBackground() {
  map_layer_ = cv::Mat(map_rect_.size(), CV_8UC3, kMapBackground);
  const cv::Point2d origin(map_rect_.x, map_rect_.y);
  auto local = [&](double x, double z) { return MapToCanvas(x, z) - origin; };
  const int t = options_.line_thickness_px;
  if (options_.map_grid_step_m > 0.0) {
    const double step = options_.map_grid_step_m;
    for (double x = std::ceil(options_.map_x_min_m / step) * step; x <= options_.map_x_max_m; x += step) {
      cv::line(map_layer_, Fixed(local(x, options_.map_z_min_m)), Fixed(local(x, options_.map_z_max_m)),
               kGridColor, 1, cv::LINE_8, kShiftBits);
    }
    for (double z = std::ceil(options_.map_z_min_m / step) * step; z <= options_.map_z_max_m; z += step) {
      cv::line(map_layer_, Fixed(local(options_.map_x_min_m, z)), Fixed(local(options_.map_x_max_m, z)),
               kGridColor, 1, cv::LINE_8, kShiftBits);
    }
  }
  if (options_.axis_length_m > 0.0) {
    const cv::Point2d o = local(0.0, 0.0);
    const cv::Point2d x_end = local(options_.axis_length_m, 0.0);
    const cv::Point2d z_end = local(0.0, options_.axis_length_m);
    cv::arrowedLine(map_layer_, Fixed(o), Fixed(x_end), kAxisColor, t, cv::LINE_8, kShiftBits, kArrowTipFraction);
    cv::arrowedLine(map_layer_, Fixed(o), Fixed(z_end), kAxisColor, t, cv::LINE_8, kShiftBits, kArrowTipFraction);
    cv::putText(map_layer_, "x", cv::Point(static_cast<int>(x_end.x) - 3 * kAxisLabelGap_px, static_cast<int>(x_end.y) - kAxisLabelGap_px),
                kFont, options_.font_scale, kAxisColor, 1, cv::LINE_8);
    cv::putText(map_layer_, "z", cv::Point(static_cast<int>(z_end.x) + kAxisLabelGap_px, static_cast<int>(z_end.y) + 3 * kAxisLabelGap_px),
                kFont, options_.font_scale, kAxisColor, 1, cv::LINE_8);
  }
}

void OperatorViewRenderer::DrawCovarianceEllipse(cv::Mat* target, const cv::Point2d& center_px,
                                                 const Eigen::Matrix2d& cov_px2,
                                                 const cv::Scalar& bgr) const {
  if (!cov_px2.allFinite() || !Finite(center_px)) return;
  const Eigen::Matrix2d symmetric = 0.5 * (cov_px2 + cov_px2.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(symmetric);
  if (eig.info() != Eigen::Success) return;
  const Eigen::Vector2d lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  const double a = std::min(options_.sigma_scale * std::sqrt(lambda(1)), options_.max_ellipse_axis_px);
  const double b = std::min(options_.sigma_scale * std::sqrt(lambda(0)), options_.max_ellipse_axis_px);
  // Far outside the target the ellipse cannot be seen; skip it (also keeps fixed point in int).
  const double reach = a + std::max(target->cols, target->rows);
  if (std::abs(center_px.x) > reach || std::abs(center_px.y) > reach) return;
  const double angle_deg = std::atan2(major.y(), major.x()) * 180.0 / M_PI;
  cv::ellipse(*target, Fixed(center_px),
              cv::Size(static_cast<int>(std::lround(a * kShiftScale)), static_cast<int>(std::lround(b * kShiftScale))),
              angle_deg, 0.0, 360.0, bgr, options_.line_thickness_px, cv::LINE_8, kShiftBits);
}

void OperatorViewRenderer::DrawCameraPanel(const cv::Mat& image, const backend::FrameResult& result) {
  cv::cvtColor(image, grey_scaled_, cv::COLOR_GRAY2BGR);
  cv::Mat panel = canvas_(camera_rect_);
  cv::resize(grey_scaled_, panel, camera_panel_size_, 0.0, 0.0, cv::INTER_NEAREST);
  CHECK(panel.data == canvas_(camera_rect_).data) << "resize reallocated the panel";

  std::vector<const backend::FeatureReport*> order;
  order.reserve(result.features.size());
  for (const backend::FeatureReport& f : result.features) order.push_back(&f);
  std::stable_sort(order.begin(), order.end(), [](const auto* a, const auto* b) {
    return DrawRank(a->status) < DrawRank(b->status);
  });
  const double s2 = options_.image_scale * options_.image_scale;
  const cv::Point2d origin(camera_rect_.x, camera_rect_.y);
  // The paper's Fig. 5 shows the features predicted in the image; the estimator also reports
  // those predicted outside it (not tried), whose ellipses would only streak across the panel.
  const auto in_image = [&](const Eigen::Vector2d& uv) {
    return uv.allFinite() && uv.x() >= kPixelEdge && uv.y() >= kPixelEdge &&
           uv.x() < image_size_.width + kPixelEdge && uv.y() < image_size_.height + kPixelEdge;
  };
  for (const backend::FeatureReport* f : order) {
    const cv::Scalar color = StatusColor(f->status);
    const Eigen::Vector2d uv = f->matched() ? f->matched_uv_px : f->predicted_uv_px;
    if (!in_image(uv)) continue;
    if (in_image(f->predicted_uv_px)) {
      DrawCovarianceEllipse(&panel, ImageToCanvas(f->predicted_uv_px) - origin, s2 * f->S_px2, color);
    }
    const cv::Point2d p = ImageToCanvas(uv) - origin;
    cv::circle(panel, Fixed(p), static_cast<int>(options_.feature_radius_px * kShiftScale), color,
               cv::FILLED, cv::LINE_8, kShiftBits);
  }
}

void OperatorViewRenderer::DrawMapPanel(const backend::FrameResult& result,
                                        const std::vector<backend::MapPointReport>& map_points,
                                        const std::optional<Eigen::Vector3d>& p_W_robot_m) {
  ExtendPaths(result, p_W_robot_m);
  cv::Mat panel = canvas_(map_rect_);
  map_layer_.copyTo(panel);
  DrawMapPoints(result, map_points, &panel);
  DrawMarkers(result, p_W_robot_m, &panel);
}

void OperatorViewRenderer::ExtendPaths(const backend::FrameResult& result,
                                       const std::optional<Eigen::Vector3d>& p_W_robot_m) {
  const cv::Point2d origin(map_rect_.x, map_rect_.y);
  const int t = options_.line_thickness_px;
  // The paths accumulate in the layer: one new segment per frame.
  if (result.bootstrapped && result.p_WI_m.allFinite()) {
    const cv::Point2d p = MapToCanvas(result.p_WI_m.x(), result.p_WI_m.z()) - origin;
    if (last_interface_px_) {
      cv::line(map_layer_, Fixed(*last_interface_px_), Fixed(p), view_colors::kTrajectory, t, cv::LINE_8, kShiftBits);
    }
    last_interface_px_ = p;
  }
  if (p_W_robot_m && p_W_robot_m->allFinite()) {
    const cv::Point2d p = MapToCanvas(p_W_robot_m->x(), p_W_robot_m->z()) - origin;
    if (last_robot_px_) {
      cv::line(map_layer_, Fixed(*last_robot_px_), Fixed(p), view_colors::kRobot, t, cv::LINE_8, kShiftBits);
    }
    last_robot_px_ = p;
  }
}

void OperatorViewRenderer::DrawMapPoints(const backend::FrameResult& result,
                                         const std::vector<backend::MapPointReport>& map_points,
                                         cv::Mat* panel) {
  const cv::Point2d origin(map_rect_.x, map_rect_.y);
  std::unordered_map<int, backend::FeatureTrackStatus> status_of;
  for (const backend::FeatureReport& f : result.features) status_of[f.id] = f.status;
  const double ppm2 = px_per_m_ * px_per_m_;
  for (const backend::MapPointReport& m : map_points) {
    if (!m.p_W_m.allFinite()) continue;
    const auto it = status_of.find(m.id);
    const cv::Scalar color = StatusColor(it == status_of.end() ? backend::FeatureTrackStatus::kNotTried : it->second);
    const cv::Point2d p = MapToCanvas(m.p_W_m.x(), m.p_W_m.z()) - origin;
    // (col, row) = -px_per_m (x, z) + const, so the pixel covariance is px_per_m² P_xz.
    Eigen::Matrix2d P_xz;
    P_xz << m.P_p_W_m2(0, 0), m.P_p_W_m2(0, 2), m.P_p_W_m2(2, 0), m.P_p_W_m2(2, 2);
    DrawCovarianceEllipse(panel, p, ppm2 * P_xz, color);
    if (std::abs(p.x) > panel->cols * 2 || std::abs(p.y) > panel->rows * 2) continue;
    if (m.known) {
      cv::circle(*panel, Fixed(p), static_cast<int>((options_.map_point_radius_px + kKnownRingExtra_px) * kShiftScale),
                 kKnownRing, 1, cv::LINE_8, kShiftBits);
    }
    cv::circle(*panel, Fixed(p), static_cast<int>(options_.map_point_radius_px * kShiftScale), color, cv::FILLED,
               cv::LINE_8, kShiftBits);
  }
}

void OperatorViewRenderer::DrawMarkers(const backend::FrameResult& result,
                                       const std::optional<Eigen::Vector3d>& p_W_robot_m, cv::Mat* panel) {
  const cv::Point2d origin(map_rect_.x, map_rect_.y);
  const int t = options_.line_thickness_px;
  if (p_W_robot_m && p_W_robot_m->allFinite() && last_robot_px_) {
    const cv::Point2d p = *last_robot_px_;
    const double h = options_.robot_marker_px;
    if (std::abs(p.x) < panel->cols * 2 && std::abs(p.y) < panel->rows * 2) {
      cv::rectangle(*panel, Fixed(p - cv::Point2d(h, h)), Fixed(p + cv::Point2d(h, h)), view_colors::kRobot, cv::FILLED,
                    cv::LINE_8, kShiftBits);
    }
  }
  if (!result.p_WI_m.allFinite()) return;
  const cv::Point2d p = MapToCanvas(result.p_WI_m.x(), result.p_WI_m.z()) - origin;
  if (std::abs(p.x) >= panel->cols * 2 || std::abs(p.y) >= panel->rows * 2) return;
  // Heading: the optical axis z^I in W, projected on the floor plane.
  const Eigen::Vector3d forward_W = result.q_WI * Eigen::Vector3d::UnitZ();
  const Eigen::Vector2d d(forward_W.x(), forward_W.z());
  if (d.norm() > 0.0 && options_.heading_length_m > 0.0) {
    const Eigen::Vector2d tip = Eigen::Vector2d(result.p_WI_m.x(), result.p_WI_m.z()) +
                                options_.heading_length_m * d.normalized();
    cv::arrowedLine(*panel, Fixed(p), Fixed(MapToCanvas(tip.x(), tip.y()) - origin), view_colors::kInterface,
                    t + 1, cv::LINE_8, kShiftBits, kArrowTipFraction);
  }
  cv::circle(*panel, Fixed(p), static_cast<int>(options_.map_point_radius_px * 2 * kShiftScale),
             view_colors::kInterface, t + 1, cv::LINE_8, kShiftBits);
}

std::optional<HealthLine> HealthStatusLine(robot::EstimateHealth health) {
  // Each line says what the robot does about the verdict, so the operator knows why it slowed
  // down or stopped.
  switch (health) {
    case robot::EstimateHealth::kTracking: return std::nullopt;
    case robot::EstimateHealth::kDoubtful: return HealthLine{"DOUBTFUL: robot slowed", view_colors::kDoubtful};
    case robot::EstimateHealth::kInconsistent:
      return HealthLine{"INCONSISTENT: robot stopped", view_colors::kFault};
    case robot::EstimateHealth::kTrackingLost: return HealthLine{"LOST: robot stopped", view_colors::kFault};
    case robot::EstimateHealth::kFilterUnhealthy:
      return HealthLine{"UNHEALTHY: robot stopped", view_colors::kFault};
    case robot::EstimateHealth::kWaitingForKnownFeatures:
      return HealthLine{"WAITING for the known features: robot stopped", view_colors::kFault};
    case robot::EstimateHealth::kVerifyingBootstrap:
      return HealthLine{"VERIFYING the start: robot held", view_colors::kDoubtful};
  }
  return std::nullopt;
}

void OperatorViewRenderer::DrawText(const backend::FrameResult& result,
                                    const std::optional<Eigen::Vector3d>& p_W_robot_m,
                                    robot::EstimateHealth health) {
  int baseline = 0;
  const cv::Size text = cv::getTextSize("Ag", kFont, options_.font_scale, 1, &baseline);
  const int pitch = static_cast<int>(std::lround(text.height * kTextLineSpacing));
  char line[256];
  std::vector<std::pair<std::string, cv::Scalar>> lines;
  std::snprintf(line, sizeof(line), "t %.3f s", core::NanosecondsToSeconds(result.t_ns));
  lines.emplace_back(line, kTextColor);
  std::snprintf(line, sizeof(line), "p_WI (%.2f, %.2f, %.2f) m", result.p_WI_m.x(), result.p_WI_m.y(),
                result.p_WI_m.z());
  lines.emplace_back(line, kTextColor);
  std::snprintf(line, sizeof(line), "map %d  measured %d  init %d", result.features_in_map,
                result.features_measured, result.features_initializing);
  lines.emplace_back(line, kTextColor);
  if (p_W_robot_m) {
    std::snprintf(line, sizeof(line), "robot (x %.2f, z %.2f) m", p_W_robot_m->x(), p_W_robot_m->z());
    lines.emplace_back(line, view_colors::kRobot);
  }
  if (!result.bootstrapped) {
    // What the start still lacks, so the operator can bring the known features into view.
    lines.emplace_back(result.bootstrap_missing.empty() ? std::string("not bootstrapped")
                                                        : result.bootstrap_missing,
                       view_colors::kFault);
  }
  if (!result.health.ok()) lines.emplace_back("unhealthy: " + result.health.message, view_colors::kFault);
  if (const std::optional<HealthLine> h = HealthStatusLine(health)) lines.emplace_back(h->text, h->color);
  int y = map_rect_.y + map_rect_.height - kTextMargin_px - pitch * static_cast<int>(lines.size() - 1);
  for (const auto& [s, color] : lines) {
    const cv::Point at(map_rect_.x + kTextMargin_px, y);
    cv::putText(canvas_, s, at + cv::Point(1, 1), kFont, options_.font_scale, kTextShadow, 1, cv::LINE_8);
    cv::putText(canvas_, s, at, kFont, options_.font_scale, color, 1, cv::LINE_8);
    y += pitch;
  }
  // Legend, top left of the map panel.
  int x = map_rect_.x + kTextMargin_px;
  const int legend_y = map_rect_.y + kTextMargin_px + text.height;
  for (const auto& [name, status] :
       {std::pair<const char*, backend::FeatureTrackStatus>{"measured", backend::FeatureTrackStatus::kMeasured},
        {"failed", backend::FeatureTrackStatus::kFailed},
        {"rejected", backend::FeatureTrackStatus::kRejected},
        {"not tried", backend::FeatureTrackStatus::kNotTried},
        {"initializing", backend::FeatureTrackStatus::kInitializing}}) {
    cv::putText(canvas_, name, cv::Point(x, legend_y), kFont, options_.font_scale, StatusColor(status), 1, cv::LINE_8);
    x += cv::getTextSize(name, kFont, options_.font_scale, 1, &baseline).width + 2 * kTextMargin_px;
  }
}

const cv::Mat& OperatorViewRenderer::Render(const cv::Mat& image, const backend::FrameResult& result,
                                            const std::vector<backend::MapPointReport>& map_points,
                                            const std::optional<Eigen::Vector3d>& p_W_robot_m,
                                            robot::EstimateHealth health) {
  if (image.type() != CV_8UC1 || image.size() != image_size_) {
    throw core::Error("operator view: expected an 8-bit grey " + std::to_string(image_size_.width) + "x" +
                      std::to_string(image_size_.height) + " image, got type " + std::to_string(image.type()) +
                      " " + std::to_string(image.cols) + "x" + std::to_string(image.rows));
  }
  DrawCameraPanel(image, result);
  DrawMapPanel(result, map_points, p_W_robot_m);
  if (options_.draw_text) DrawText(result, p_W_robot_m, health);
  return canvas_;
}

}  // namespace mimic::tools::teleop
