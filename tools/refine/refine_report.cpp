#include "tools/refine/refine_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "core/number_format.h"
#include "core/text_table.h"
#include "tools/common/json_file.h"
#include "tools/eval/statistics.h"
#include "tools/eval/statistics_json.h"

namespace mimic::tools::refine {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegreesPerRadian = 180.0 / M_PI;
constexpr int kFigureDigits = 6;  // significant digits in report.md (report.json has all)

std::string Significant(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.*g", kFigureDigits, value);
  return buffer;
}

// The map error of each feature in an evaluation with --scenario, by feature id.
std::map<std::int64_t, double> MapErrors(const eval::EvalReport& report) {
  std::map<std::int64_t, double> errors;
  if (!report.map_accuracy) return errors;
  for (const eval::MapPointError& p : report.map_accuracy->points) errors[p.feature_id] = p.error_m;
  return errors;
}

double ErrorOf(const std::map<std::int64_t, double>& errors, std::int64_t id) {
  const auto it = errors.find(id);
  return it == errors.end() ? kNaN : it->second;
}

std::vector<double> RefinedDisplacements(const RefineResult& result) {
  std::vector<double> d;
  for (const FeatureChange& f : result.features) {
    if (f.refined) d.push_back(f.displacement_m());
  }
  return d;
}

int CountFeatures(const RefineResult& result, bool known, bool refined) {
  int n = 0;
  for (const FeatureChange& f : result.features) n += (f.known == known && f.refined == refined) ? 1 : 0;
  return n;
}

Json Chi2Json(const backend::smoother::ResidualStatistics& s) {
  return {{"reprojection_chi2", s.reprojection_chi2},
          {"reprojection_residuals", s.reprojection_residuals},
          {"orientation_chi2", s.orientation_chi2},
          {"orientation_residuals", s.orientation_residuals},
          {"accel_chi2", s.accel_chi2},
          {"accel_residuals", s.accel_residuals},
          {"gyro_chi2", s.gyro_chi2},
          {"gyro_residuals", s.gyro_residuals}};
}

// One side (before or after) of the trajectory and map comparison.
Json SideJson(const eval::EvalReport& side) {
  Json json = {{"poses", side.estimate_aligned.size()}};
  if (side.trajectory) {
    json["pairs"] = side.trajectory->pairs;
    json["ate_translation_m"] = eval::StatisticsJson(side.trajectory->ape.translation);
    json["ate_rotation_deg"] = eval::StatisticsJson(side.trajectory->ape.rotation);
  }
  if (side.map_accuracy) json["map_error_m"] = eval::StatisticsJson(side.map_accuracy->error_m);
  return json;
}

}  // namespace

void WriteDisplacementCsv(const RefineReport& report, const std::string& path) {
  const std::map<std::int64_t, double> before = MapErrors(report.before);
  const std::map<std::int64_t, double> after = MapErrors(report.after);
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "#feature_id,known,refined,observations,x_before_W [m],y_before_W [m],z_before_W [m],"
         "x_after_W [m],y_after_W [m],z_after_W [m],displacement [m],error_before [m],"
         "error_after [m]\n";
  for (const FeatureChange& f : report.result.features) {
    out << f.id << ',' << (f.known ? 1 : 0) << ',' << (f.refined ? 1 : 0) << ',' << f.observations;
    for (const Eigen::Vector3d* p : {&f.p_before_W_m, &f.p_after_W_m}) {
      for (int i = 0; i < 3; ++i) out << ',' << core::FormatExact((*p)[i]);
    }
    out << ',' << core::FormatExact(f.displacement_m()) << ',' << core::FormatExact(ErrorOf(before, f.id))
        << ',' << core::FormatExact(ErrorOf(after, f.id)) << '\n';
  }
  writer.Commit();
}

void WriteReportJson(const RefineReport& report, const std::string& path) {
  const RefineResult& r = report.result;
  const RefineFlags& flags = report.flags;
  const Eigen::Vector3d& d = r.solve.alignment_correction_rad;
  // f = s f̂, the calibration's f̂ (smoother.sigma_focal_scale)
  Json focal_scale = {{"estimate", r.solve.focal_scale}};
  if (r.solve.focal_scale_sigma) focal_scale["sigma"] = *r.solve.focal_scale_sigma;
  Json json = {
      {"inputs",
       {{"run", flags.run_dir},
        {"dataset", flags.dataset_dir},
        {"config", flags.config_file},
        {"scenario", flags.scenario_file}}},
      {"frames", r.frames},
      {"keyframes", r.keyframes},
      {"every_frame_a_keyframe", r.every_frame},
      {"matched_observations", r.matched_observations},
      {"residual_blocks", r.residual_blocks},
      {"pose_covariance", r.pose_covariance_from_run ? "run" : "none"},
      {"orientation_source", r.orientation_source},
      {"alignment",
       {{"readings", r.alignment_readings},
        {"q_WO_wxyz", {r.q_WO.w(), r.q_WO.x(), r.q_WO.y(), r.q_WO.z()}},
        {"correction_rad", {d.x(), d.y(), d.z()}}}},
      {"focal_scale", focal_scale},
      {"solver",
       {{"iterations", r.solve.iterations},
        {"initial_cost", r.solve.initial_cost},
        {"final_cost", r.solve.final_cost},
        {"termination", r.solve.termination},
        {"usable", r.solve.usable},
        {"solve_time_s", r.solve.solve_time_s}}},
      {"chi2_before", Chi2Json(r.solve.before)},
      {"chi2_after", Chi2Json(r.solve.after)},
      {"refine_time_s", report.refine_time_s},
      {"features",
       {{"count", r.features.size()},
        {"refined", CountFeatures(r, false, true)},
        {"not_refined", CountFeatures(r, false, false)},
        {"known", CountFeatures(r, true, false)},
        {"displacement_m", eval::StatisticsJson(eval::Summarize(RefinedDisplacements(r)))}}},
      {"before", SideJson(report.before)},
      {"after", SideJson(report.after)},
      {"notes", report.notes}};
  WriteJsonFile(path, std::move(json));
}

void WriteReportMarkdown(const RefineReport& report, const std::string& path) {
  const RefineResult& r = report.result;
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "# mimic_refine report\n\n"
      << "- run: `" << report.flags.run_dir << "`, dataset: `" << report.flags.dataset_dir
      << "`, config: `" << report.flags.config_file << "`"
      << (report.flags.scenario_file.empty() ? "" : ", scenario: `" + report.flags.scenario_file + "`")
      << "\n"
      << "- keyframes: " << r.keyframes << " of " << r.frames << " frames"
      << (r.every_frame ? " (every frame)" : " (trajectory.tum holds the keyframes only)") << "\n"
      << "- matched observations: " << r.matched_observations << "; residual blocks: "
      << r.residual_blocks << "\n"
      << "- start pose covariance: "
      << (r.pose_covariance_from_run ? "pose_covariance.csv" : "none (the start prior's floors)") << "\n"
      << "- orientation: " << r.orientation_source << "; R^WO from " << r.alignment_readings
      << " readings, corrected by " << Significant(r.solve.alignment_correction_rad.norm() * kDegreesPerRadian)
      << " deg\n"
      << "- focal length: " << Significant(r.solve.focal_scale) << " times the calibration's"
      << (r.solve.focal_scale_sigma ? " (sigma " + Significant(*r.solve.focal_scale_sigma) + ")"
                                    : "")
      << "\n"
      << "- solver: " << r.solve.iterations << " iterations, cost " << Significant(r.solve.initial_cost)
      << " -> " << Significant(r.solve.final_cost) << ", " << r.solve.termination
      << (r.solve.usable ? "" : " (NOT usable)") << ", " << Significant(r.solve.solve_time_s)
      << " s solving; " << Significant(report.refine_time_s) << " s in all\n\n";

  out << "## Residuals (chi-square, without the robust loss)\n\n"
      << "| kind | residuals | before | after |\n|---|---|---|---|\n";
  const auto& b = r.solve.before;
  const auto& a = r.solve.after;
  out << "| reprojection | " << a.reprojection_residuals << " | " << Significant(b.reprojection_chi2)
      << " | " << Significant(a.reprojection_chi2) << " |\n"
      << "| orientation | " << a.orientation_residuals << " | " << Significant(b.orientation_chi2)
      << " | " << Significant(a.orientation_chi2) << " |\n"
      << "| accelerometer | " << a.accel_residuals << " | " << Significant(b.accel_chi2) << " | "
      << Significant(a.accel_chi2) << " |\n"
      << "| gyroscope | " << a.gyro_residuals << " | " << Significant(b.gyro_chi2) << " | "
      << Significant(a.gyro_chi2) << " |\n\n";

  out << "## Before and after (mimic_eval's figures)\n\n"
      << "| | poses | ATE rmse [m] | ATE max [m] | rotation rmse [deg] | map rmse [m] | map median [m] | map max [m] | map features |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, side] : {std::pair<const char*, const eval::EvalReport*>{"filter", &report.before},
                                   {"refined", &report.after}}) {
    out << "| " << name << " | " << side->estimate_aligned.size() << " | ";
    if (side->trajectory) {
      const auto& ape = side->trajectory->ape;
      out << Significant(ape.translation.rmse) << " | " << Significant(ape.translation.max) << " | "
          << Significant(ape.rotation.rmse) << " | ";
    } else {
      out << "n/a | n/a | n/a | ";
    }
    if (side->map_accuracy) {
      const auto& m = side->map_accuracy->error_m;
      out << Significant(m.rmse) << " | " << Significant(m.median) << " | " << Significant(m.max)
          << " | " << m.count << " |\n";
    } else {
      out << "n/a | n/a | n/a | n/a |\n";
    }
  }

  const eval::ErrorStatistics moved = eval::Summarize(RefinedDisplacements(r));
  out << "\n## Features\n\n"
      << r.features.size() << " in map.csv: " << CountFeatures(r, false, true) << " refined, "
      << CountFeatures(r, false, false) << " not in the problem (kept the filter's value), "
      << CountFeatures(r, true, false) << " known (fixed). Displacement of the refined ones: "
      << "rmse " << Significant(moved.rmse) << " m, median " << Significant(moved.median)
      << " m, max " << Significant(moved.max) << " m. Per feature: `" << kDisplacementCsvFile << "`.\n";
  if (!report.notes.empty()) {
    out << "\n## Notes\n\n";
    for (const std::string& note : report.notes) out << "- " << note << "\n";
  }
  writer.Commit();
}

}  // namespace mimic::tools::refine
