#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/text_table.h"
#include "tools/eval/report_files.h"

namespace mimic::tools::eval {

namespace {

// Error statistics keep 8 significant digits: more than evo prints, so its figures can be
// compared digit by digit.
constexpr int kStatisticsDigits = 8;
// Positions in metres to the millimetre (the paper's tables give centimetres).
constexpr int kPositionDecimals = 3;
constexpr int kPixelDecimals = 1;
constexpr int kTimingDecimals = 1;       // ms and Hz in the table, as the paper's Table III
constexpr int kTimingSummaryDecimals = 2;
constexpr int kFitInterceptDecimals = 3;
constexpr int kFitSlopeDecimals = 4;
constexpr int kStageDecimals = 3;
constexpr int kPercentDecimals = 1;
constexpr int kBoundDigits = 5;
constexpr double kPercent = 100.0;

std::string Significant(double value, int digits = kStatisticsDigits) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string Pair(const Eigen::Vector2d& v) {
  return "(" + Fixed(v.x(), kPositionDecimals) + ", " + Fixed(v.y(), kPositionDecimals) + ")";
}

std::string Triple(const Eigen::Vector3d& v) {
  return "(" + Fixed(v.x(), kPositionDecimals) + ", " + Fixed(v.y(), kPositionDecimals) + ", " +
         Fixed(v.z(), kPositionDecimals) + ")";
}

std::string StatisticsCells(const ErrorStatistics& s) {
  return Significant(s.rmse) + " | " + Significant(s.mean) + " | " + Significant(s.median) + " | " +
         Significant(s.std) + " | " + Significant(s.min) + " | " + Significant(s.max);
}

void WriteTrajectory(std::ostream& out, const EvalReport& report) {
  const TrajectorySection& t = *report.trajectory;
  out << "## Trajectory\n\n"
      << "- reference: `" << t.reference_source << "` (" << t.reference_format << ", "
      << t.reference_poses << " poses)\n"
      << "- estimate: `" << t.estimate_source << "` (" << t.estimate_format << ", "
      << t.estimate_poses << " poses)\n";
  if (t.associated_by_index) {
    out << "- association: by index, " << t.pairs << " pairs\n";
  } else {
    out << "- association: by timestamp within "
        << Significant(core::NanosecondsToSeconds(report.options.association.max_difference_ns))
        << " s, " << t.pairs << " pairs\n";
  }
  out << "- alignment: " << core::AlignmentMethodName(report.alignment)
      << " (scale " << Significant(report.S_RE.scale) << ")\n\n";
  out << "### Absolute trajectory error\n\n"
      << "| | rmse | mean | median | std | min | max |\n|---|---|---|---|---|---|---|\n"
      << "| translation [m] | " << StatisticsCells(t.ape.translation) << " |\n"
      << "| rotation [deg] | " << StatisticsCells(t.ape.rotation) << " |\n\n";
  if (!t.rpe.empty()) {
    out << "### Relative pose error (consecutive pairs)\n\n"
        << "| delta | pairs | translation [m]: rmse | mean | median | std | min | max | "
           "rotation [deg]: rmse | mean | max |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const RelativeError& rpe : t.rpe) {
      out << "| " << Significant(rpe.delta) << " " << DeltaUnitName(rpe.unit) << " | "
          << rpe.pairs.size() << " | " << StatisticsCells(rpe.translation) << " | "
          << Significant(rpe.rotation.rmse) << " | " << Significant(rpe.rotation.mean) << " | "
          << Significant(rpe.rotation.max) << " |\n";
    }
    out << "\n";
  }
}

void WriteMarkers(std::ostream& out, const MarkerTable& table) {
  out << "## Floor markers (the paper's Table II)\n\n"
      << "| Frame no. | Marker | User's position [m] (x^W, z^W) | Estimated position [m] "
         "(x^W, z^W) | Error [m] (dx, dz) | Horizontal error [m] |\n"
      << "|---|---|---|---|---|---|\n";
  for (const MarkerRow& row : table.rows) {
    if (row.has_estimate) {
      out << "| " << row.frame << " | " << row.marker_id << " | " << Pair(row.true_xz_m) << " | "
          << Pair(row.estimated_xz_m) << " | " << Pair(row.error_xz_m) << " | "
          << Fixed(row.horizontal_error_m, kPositionDecimals) << " |\n";
    } else {
      out << "| - | " << row.marker_id << " | " << Pair(row.true_xz_m)
          << " | no frame near t = " << row.t_ns << " ns | | |\n";
    }
  }
  out << "\nHorizontal error over " << table.horizontal_error.count << " markers: rmse "
      << Significant(table.horizontal_error.rmse) << " m, mean "
      << Significant(table.horizontal_error.mean) << " m, max "
      << Significant(table.horizontal_error.max) << " m.\n\n";
}

void WriteKnownObjects(std::ostream& out, const std::vector<KnownObjectRow>& rows) {
  out << "## Known objects (the paper's Fig. 6)\n\n"
      << "| Object | True position [m] | Feature | Matched by | Promoted at frame | Position at "
         "promotion [m] | Error [m] | Final position [m] | Error [m] | Final sigma [m] |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const KnownObjectRow& row : rows) {
    out << "| " << row.name << " | " << Triple(row.p_true_W_m) << " | ";
    if (row.match == ObjectMatch::kNone) {
      out << "none within the match distance | | | | | | | |\n";
      continue;
    }
    out << row.feature_id << " | " << ObjectMatchName(row.match) << " | " << row.promoted_frame
        << " | " << Triple(row.p_at_promotion_W_m) << " | "
        << Fixed(row.error_at_promotion_m, kPositionDecimals) << " | " << Triple(row.p_final_W_m)
        << " | " << Fixed(row.error_final_m, kPositionDecimals) << " | "
        << Fixed(row.final_sigma_m, kPositionDecimals) << " |\n";
  }
  out << "\n";
}

void WriteMapAccuracy(std::ostream& out, const MapAccuracy& map) {
  const ErrorStatistics& e = map.error_m;
  out << "## Map accuracy\n\n"
      << "Each feature's true point: the ray through the pixel it was detected at, from the "
         "true pose at that frame, cast in the scene of `"
      << map.scenario_file << "` (where the pixel lies on an occluding contour, the occluder's contour point "
         "nearest it). " << map.features << " features in the map: " << e.count << " measured ("
      << map.at_surface_boundary << " on a surface boundary), " << map.known_excluded << " known (left out), " << map.no_hit
      << " whose ray meets nothing, " << map.no_pixel << " without a detection pixel, "
      << map.no_ground_truth << " outside the ground truth.\n\n"
      << "| | rmse | mean | median | std | min | max |\n|---|---|---|---|---|---|---|\n"
      << "| point error [m] | " << StatisticsCells(e) << " |\n\n";
  if (map.points.empty()) return;
  out << "| Feature | First frame | Pixel (u0, v0) | Surface | True position [m] | Estimated "
         "position [m] | Error [m] |\n|---|---|---|---|---|---|---|\n";
  for (const MapPointError& point : map.points) {
    out << "| " << point.feature_id << " | " << point.first_frame << " | ("
        << Fixed(point.first_uv_px.x(), kPixelDecimals) << ", "
        << Fixed(point.first_uv_px.y(), kPixelDecimals) << ") | " << point.surface
        << (point.at_surface_boundary ? " (boundary)" : "") << " | "
        << Triple(point.p_true_W_m) << " | " << Triple(point.p_estimated_W_m) << " | "
        << Fixed(point.error_m, kPositionDecimals) << " |\n";
  }
  out << "\n";
}

void WriteConsistency(std::ostream& out, const ConsistencyResult& c) {
  const double percent = kPercent * c.bounds.confidence;
  out << "## Consistency (NEES)\n\n"
      << c.samples.size() << " frames of " << c.rows << " covariance rows ("
      << c.skipped_unmatched << " without a matching pose, " << c.skipped_singular
      << " with a covariance that is not positive definite). A consistent filter has a mean "
         "NEES of "
      << Significant(c.bounds.dof) << " and about " << Significant(percent)
      << "% of the frames inside the per-frame bounds.\n\n"
      << "| | mean | median | max | inside [" << Significant(c.bounds.lower, kBoundDigits) << ", "
      << Significant(c.bounds.upper, kBoundDigits) << "] |\n|---|---|---|---|---|\n"
      << "| position NEES (" << Significant(c.bounds.dof) << " dof) | "
      << Significant(c.position.mean) << " | " << Significant(c.position.median) << " | "
      << Significant(c.position.max) << " | " << Fixed(kPercent * c.position_fraction_inside, kPercentDecimals)
      << "% |\n"
      << "| orientation NEES (" << Significant(c.bounds.dof) << " dof) | "
      << Significant(c.orientation.mean) << " | " << Significant(c.orientation.median) << " | "
      << Significant(c.orientation.max) << " | "
      << Fixed(kPercent * c.orientation_fraction_inside, kPercentDecimals) << "% |\n\n";
}

void WriteTiming(std::ostream& out, const TimingTable& t) {
  out << "## Timing (the paper's Table III)\n\n"
      << "| Features in the map | Frames | Mean features | Period [ms] mean | median | max | "
         "Frequency [Hz] |\n|---|---|---|---|---|---|---|\n";
  for (const TimingBin& bin : t.bins) {
    out << "| " << bin.min_features;
    if (bin.max_features != bin.min_features) out << "-" << bin.max_features;
    out << " | " << bin.frames << " | " << Fixed(bin.mean_features, kTimingDecimals) << " | "
        << Fixed(bin.total_ms.mean, kTimingDecimals) << " | "
        << Fixed(bin.total_ms.median, kTimingDecimals) << " | "
        << Fixed(bin.total_ms.max, kTimingDecimals) << " | " << Fixed(bin.rate_hz, kTimingDecimals)
        << " |\n";
  }
  out << "\nAll " << t.total_ms.count << " frames: mean " << Fixed(t.total_ms.mean, kTimingSummaryDecimals)
      << " ms, median " << Fixed(t.total_ms.median, kTimingSummaryDecimals) << " ms, max "
      << Fixed(t.total_ms.max, kTimingSummaryDecimals) << " ms.";
  if (t.has_fit) {
    out << " Least-squares line: " << Fixed(t.fit_intercept_ms, kFitInterceptDecimals) << " ms + "
        << Fixed(t.fit_slope_ms_per_feature, kFitSlopeDecimals) << " ms per feature.";
  }
  out << "\n\n";
  if (!t.stage_names.empty()) {
    out << "| Stage | Mean [ms] |\n|---|---|\n";
    for (std::size_t s = 0; s < t.stage_names.size(); ++s) {
      out << "| " << t.stage_names[s] << " | " << Fixed(t.mean_stage_ms[s], kStageDecimals) << " |\n";
    }
    out << "\n";
  }
}

}  // namespace

void WriteReportMarkdown(const EvalReport& report, const std::string& path,
                         const std::vector<std::string>& plot_files) {
  core::AtomicFileWriter writer(path);
  std::ostream& out = writer.stream();
  out << "# mimic_eval report\n\n";
  if (report.options.run_mode()) {
    out << "Run `" << report.options.run_dir << "` against dataset `" << report.options.dataset_dir
        << "`.\n\n";
  } else {
    out << "Estimate `" << report.options.estimate_file << "` against reference `"
        << report.options.reference_file << "`.\n\n";
  }
  if (report.markers) WriteMarkers(out, *report.markers);
  if (report.known_objects) WriteKnownObjects(out, *report.known_objects);
  if (report.map_accuracy) WriteMapAccuracy(out, *report.map_accuracy);
  if (report.trajectory) WriteTrajectory(out, report);
  if (report.consistency) WriteConsistency(out, *report.consistency);
  if (report.timing) WriteTiming(out, *report.timing);
  if (!plot_files.empty()) {
    out << "## Plots\n\n";
    for (const std::string& file : plot_files) out << "![" << file << "](" << file << ")\n\n";
  }
  if (!report.notes.empty()) {
    out << "## Notes\n\n";
    for (const std::string& note : report.notes) out << "- " << note << "\n";
    out << "\n";
  }
  writer.Commit();
}

}  // namespace mimic::tools::eval
