#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/rotation.h"
#include "tools/eval/plot_canvas.h"
#include "tools/eval/report_files.h"

namespace mimic::tools::eval {

namespace {

namespace fs = std::filesystem;

const char* const kTopDownFile = "trajectory_topdown.png";
const char* const kErrorFile = "error_over_time.png";
const char* const kNeesFile = "nees_over_time.png";
const char* const kTimingFile = "timing_vs_map_size.png";
const char* const kAxisNames[] = {"x", "y", "z"};
// A plot axis counts as a coordinate axis when its direction is this close to one.
constexpr double kAxisAlignment = 0.999;
constexpr double kPercent = 100.0;

// The view from above: the page's right and up directions in the reference frame, with
// right x page-up = up (so the up axis points at the viewer).
struct TopDownView {
  Eigen::Vector3d right;
  Eigen::Vector3d page_up;
  std::string right_label;
  std::string page_up_label;
  double right_tick_sign = 1.0;
};

std::string AxisLabel(const Eigen::Vector3d& direction, const std::string& frame_suffix,
                      double* tick_sign) {
  Eigen::Index k = 0;
  direction.cwiseAbs().maxCoeff(&k);
  *tick_sign = 1.0;
  if (std::abs(direction(k)) < kAxisAlignment) return "horizontal [m]";
  *tick_sign = direction(k) > 0.0 ? 1.0 : -1.0;
  return std::string(kAxisNames[k]) + frame_suffix + " [m]" +
         (*tick_sign < 0.0 ? " (grows to the left)" : "");
}

TopDownView MakeTopDownView(const Eigen::Vector3d& up, const std::string& frame_suffix) {
  const Eigen::Vector3d u = up.normalized();
  Eigen::Index k = 0;
  u.cwiseAbs().maxCoeff(&k);
  // "Forward" is the axis after the up axis (z for y up: mimic's W looks along +z).
  Eigen::Vector3d forward = Eigen::Vector3d::Unit((k + 1) % 3);
  forward = (forward - forward.dot(u) * u).normalized();
  TopDownView view;
  view.page_up = forward;
  view.right = forward.cross(u);
  double sign = 1.0;
  view.right_label = AxisLabel(view.right, frame_suffix, &view.right_tick_sign);
  view.page_up_label = AxisLabel(view.page_up, frame_suffix, &sign);
  return view;
}

void Project(const TopDownView& view, const core::Trajectory& poses, std::vector<double>* h,
             std::vector<double>* v) {
  for (const core::StampedPose& pose : poses) {
    h->push_back(view.right.dot(pose.p_RB));
    v->push_back(view.page_up.dot(pose.p_RB));
  }
}

std::vector<double> SecondsSince(core::Timestamp_ns t0_ns, const core::Trajectory& poses) {
  std::vector<double> t_s;
  for (const core::StampedPose& pose : poses) t_s.push_back(core::NanosecondsToSeconds(pose.t_ns - t0_ns));
  return t_s;
}

void PlotTopDown(const EvalReport& report, const std::string& path) {
  const bool run = report.options.run_mode();
  // Hershey fonts have no superscript (nor '^'): "x_W" stands for x^W.
  const TopDownView view = MakeTopDownView(report.options.up, run ? "_W" : "");
  Plot plot("Trajectory seen from above", view.right_label, view.page_up_label);
  plot.SetEqualAspect();
  plot.SetXTickSign(view.right_tick_sign);
  if (report.trajectory) {
    std::vector<double> h, v;
    Project(view, report.trajectory->reference_full, &h, &v);
    // Wider than the estimate, so it still shows where the two coincide.
    plot.AddLine(h, v, plot_colors::kReference, "ground truth", 4);
  }
  std::vector<double> h, v;
  Project(view, report.estimate_aligned, &h, &v);
  plot.AddLine(h, v, plot_colors::kEstimate,
               "estimate (alignment " + core::AlignmentMethodName(report.alignment) + ")", 2);
  // Floor markers are (x^W, z^W): drawn when the view is mimic's, y up.
  const bool y_up = std::abs(report.options.up.normalized().y()) >= kAxisAlignment;
  if (run && y_up && !report.marker_map.floor_markers.empty()) {
    std::vector<double> mh, mv;
    std::vector<std::string> labels;
    for (const core::FloorMarker& marker : report.marker_map.floor_markers) {
      const Eigen::Vector3d p(marker.x_W_m, 0.0, marker.z_W_m);
      mh.push_back(view.right.dot(p));
      mv.push_back(view.page_up.dot(p));
      labels.push_back(std::to_string(marker.id));
    }
    plot.AddLabeledMarkers(mh, mv, labels, plot_colors::kMarker, "floor markers");
    if (report.markers) {
      std::vector<double> eh, ev;
      for (const MarkerRow& row : report.markers->rows) {
        if (!row.has_estimate) continue;
        const Eigen::Vector3d p(row.estimated_xz_m.x(), 0.0, row.estimated_xz_m.y());
        eh.push_back(view.right.dot(p));
        ev.push_back(view.page_up.dot(p));
      }
      plot.AddPoints(eh, ev, plot_colors::kSecondary, "estimate at marker events");
    }
  }
  plot.Save(path);
}

void PlotErrorOverTime(const EvalReport& report, const std::string& path) {
  const bool by_index = report.trajectory && report.trajectory->associated_by_index;
  Plot plot("Position error over time", by_index ? "pose index" : "time since the first pose [s]",
            "error [m]");
  const core::Timestamp_ns t0_ns =
      report.estimate_aligned.empty() ? 0 : report.estimate_aligned.front().t_ns;
  if (report.trajectory) {
    std::vector<double> t = SecondsSince(t0_ns, report.trajectory->ape.reference);
    if (by_index) {
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i);
    }
    plot.AddLine(t, report.trajectory->ape.translation_m, plot_colors::kEstimate,
                 "absolute position error (" + core::AlignmentMethodName(report.alignment) + ")", 1);
  }
  if (report.markers && !by_index) {
    std::vector<double> t, e;
    for (const MarkerRow& row : report.markers->rows) {
      if (!row.has_estimate) continue;
      t.push_back(core::NanosecondsToSeconds(row.t_ns - t0_ns));
      e.push_back(row.horizontal_error_m);
    }
    plot.AddLabeledMarkers(t, e, {}, plot_colors::kMarker, "horizontal error at floor markers");
  }
  plot.Save(path);
}

void PlotNees(const ConsistencyResult& c, const std::string& path) {
  Plot plot("NEES over time (log scale)", "time since the first frame [s]", "NEES (3 dof)");
  plot.SetLogY();
  std::vector<double> t, position, orientation;
  for (const NeesSample& s : c.samples) {
    t.push_back(core::NanosecondsToSeconds(s.t_ns - c.samples.front().t_ns));
    position.push_back(s.position);
    orientation.push_back(s.orientation);
  }
  // Points, not lines: a NEES of 0 has no place on the log axis and would break a line.
  plot.AddPoints(t, position, plot_colors::kEstimate, "position NEES");
  plot.AddPoints(t, orientation, plot_colors::kSecondary, "orientation NEES");
  char label[96];
  std::snprintf(label, sizeof(label), "%.0f%% bounds [%.4g, %.4g]", kPercent * c.bounds.confidence,
                c.bounds.lower, c.bounds.upper);
  plot.AddHorizontalLine(c.bounds.upper, plot_colors::kBound, label);
  plot.AddHorizontalLine(c.bounds.lower, plot_colors::kBound, "");
  plot.AddHorizontalLine(c.bounds.dof, plot_colors::kReference, "expected mean (dof)");
  plot.Save(path);
}

void PlotTiming(const EvalReport& report, const std::string& path) {
  Plot plot("Time per frame against map size", "features in the map", "time per frame [ms]");
  std::vector<double> n, ms;
  for (const FrameTiming& frame : report.timing_frames.frames) {
    n.push_back(frame.features_in_map);
    ms.push_back(frame.total_ms);
  }
  plot.AddPoints(n, ms, plot_colors::kEstimate, "frames");
  const TimingTable& t = *report.timing;
  std::vector<double> bin_n, bin_ms;
  for (const TimingBin& bin : t.bins) {
    bin_n.push_back(bin.mean_features);
    bin_ms.push_back(bin.total_ms.mean);
  }
  plot.AddLine(bin_n, bin_ms, plot_colors::kMarker, "mean per map-size bin", 2);
  if (t.has_fit && !n.empty()) {
    const auto [lo, hi] = std::minmax_element(n.begin(), n.end());
    plot.AddLine({*lo, *hi},
                 {t.fit_intercept_ms + t.fit_slope_ms_per_feature * *lo,
                  t.fit_intercept_ms + t.fit_slope_ms_per_feature * *hi},
                 plot_colors::kSecondary, "least-squares line", 1);
  }
  plot.Save(path);
}

}  // namespace

std::vector<std::string> WritePlots(const EvalReport& report, const std::string& dir) {
  std::vector<std::string> files;
  const auto path = [&](const char* file) { return (fs::path(dir) / file).string(); };
  if (!report.estimate_aligned.empty()) {
    PlotTopDown(report, path(kTopDownFile));
    files.push_back(kTopDownFile);
  }
  if (report.trajectory || (report.markers && !report.markers->rows.empty())) {
    PlotErrorOverTime(report, path(kErrorFile));
    files.push_back(kErrorFile);
  }
  if (report.consistency && !report.consistency->samples.empty()) {
    PlotNees(*report.consistency, path(kNeesFile));
    files.push_back(kNeesFile);
  }
  if (report.timing && !report.timing_frames.frames.empty()) {
    PlotTiming(report, path(kTimingFile));
    files.push_back(kTimingFile);
  }
  return files;
}

}  // namespace mimic::tools::eval
