#include "tools/refine/refine_report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <algorithm>
#include <map>
#include <optional>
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

int CountKnown(const RefineResult& result) {
  return static_cast<int>(std::count_if(result.features.begin(), result.features.end(),
                                        [](const FeatureChange& f) { return f.known; }));
}

int CountRefined(const RefineResult& result) {
  return static_cast<int>(std::count_if(result.features.begin(), result.features.end(),
                                        [](const FeatureChange& f) { return f.refined; }));
}

int CountRemoved(const RefineResult& result, std::optional<RemovalReason> reason = std::nullopt) {
  return static_cast<int>(std::count_if(result.features.begin(), result.features.end(), [&](const FeatureChange& f) {
    return f.removed && (!reason || *f.removed == *reason);
  }));
}

constexpr RemovalReason kReasons[] = {RemovalReason::kUnobserved, RemovalReason::kParallax,
                                      RemovalReason::kResiduals, RemovalReason::kSigma};

// The figures the cleaning tested (map_cleaning.h), NaN where the problem gave none.
struct FeatureFigures {
  double parallax_deg = kNaN;
  double rms_residual_sigma = kNaN;
  double max_residual_sigma = kNaN;
  double sigma_m = kNaN;  // the largest standard deviation of its marginal covariance
};

FeatureFigures FiguresOf(const FeatureChange& f) {
  FeatureFigures figures;
  if (!f.diagnostics) return figures;
  const backend::smoother::PointDiagnostics& d = *f.diagnostics;
  figures.parallax_deg = d.parallax_rad * kDegreesPerRadian;
  if (d.observations > 0) {
    figures.rms_residual_sigma = d.rms_residual_sigma;
    figures.max_residual_sigma = d.max_residual_sigma;
  }
  if (d.covariance_W_m2) figures.sigma_m = LargestSigma(*d.covariance_W_m2);
  return figures;
}

// JSON has no NaN: a figure the problem did not give is null.
Json NumberOrNull(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

const char* StatusOf(const FeatureChange& f) {
  if (f.known) return "known";
  return f.removed ? "removed" : "refined";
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

// Each removed feature: why, when, and the figures it was tested on.
Json RemovedFeaturesJson(const RefineReport& report) {
  const std::map<std::int64_t, double> before = MapErrors(report.before);
  Json list = Json::array();
  for (const FeatureChange& f : report.result.features) {
    if (!f.removed) continue;
    const FeatureFigures figures = FiguresOf(f);
    list.push_back({{"feature_id", f.id},
                    {"reason", RemovalReasonName(*f.removed)},
                    {"removed_after_solve", f.removed_after_solve},
                    {"observations", f.observations},
                    {"parallax_deg", NumberOrNull(figures.parallax_deg)},
                    {"rms_residual_sigma", NumberOrNull(figures.rms_residual_sigma)},
                    {"max_residual_sigma", NumberOrNull(figures.max_residual_sigma)},
                    {"sigma_m", NumberOrNull(figures.sigma_m)},
                    {"error_before_m", NumberOrNull(ErrorOf(before, f.id))}});
  }
  return list;
}

}  // namespace

void WriteDisplacementCsv(const RefineReport& report, const std::string& path) {
  const std::map<std::int64_t, double> before = MapErrors(report.before);
  const std::map<std::int64_t, double> after = MapErrors(report.after);
  core::AtomicFileWriter writer(path);
  std::ofstream& out = writer.stream();
  out << "#feature_id,known,refined,observations,x_before_W [m],y_before_W [m],z_before_W [m],"
         "x_after_W [m],y_after_W [m],z_after_W [m],displacement [m],error_before [m],"
         "error_after [m],status,reason,parallax [deg],rms_residual [sigma],max_residual [sigma],"
         "sigma [m]\n";
  for (const FeatureChange& f : report.result.features) {
    out << f.id << ',' << (f.known ? 1 : 0) << ',' << (f.refined ? 1 : 0) << ',' << f.observations;
    for (const Eigen::Vector3d* p : {&f.p_before_W_m, &f.p_after_W_m}) {
      for (int i = 0; i < 3; ++i) out << ',' << core::FormatExact((*p)[i]);
    }
    out << ',' << core::FormatExact(f.displacement_m()) << ',' << core::FormatExact(ErrorOf(before, f.id))
        << ',' << core::FormatExact(ErrorOf(after, f.id)) << ',' << StatusOf(f) << ','
        << (f.removed ? RemovalReasonName(*f.removed) : "");
    const FeatureFigures figures = FiguresOf(f);
    for (double value : {figures.parallax_deg, figures.rms_residual_sigma, figures.max_residual_sigma,
                         figures.sigma_m}) {
      out << ',' << core::FormatExact(value);
    }
    out << '\n';
  }
  writer.Commit();
}

void WriteReportJson(const RefineReport& report, const std::string& path) {
  const RefineResult& r = report.result;
  const RefineFlags& flags = report.flags;
  const Eigen::Vector3d& d = r.solve.alignment_correction_rad;
  // f = s f̂, the calibration's f̂ (smoother.sigma_focal_scale)
  Json focal_scale = {{"estimate", r.solve.focal_scale}};
  Json removed_by_reason = Json::object();
  for (const RemovalReason reason : kReasons) removed_by_reason[RemovalReasonName(reason)] = CountRemoved(r, reason);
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
       {{"solves", r.solve.solves},
        {"iterations", r.solve.iterations},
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
        {"refined", CountRefined(r)},
        {"removed", CountRemoved(r)},
        {"removed_by_reason", removed_by_reason},
        {"known", CountKnown(r)},
        {"displacement_m", eval::StatisticsJson(eval::Summarize(RefinedDisplacements(r)))}}},
      {"cleaning",
       {{"min_triangulation_angle_deg", report.cleaning.min_triangulation_angle_deg},
        {"max_reprojection_rms_sigma", report.cleaning.max_reprojection_rms_sigma},
        {"max_point_sigma_m", report.cleaning.max_point_sigma_m},
        {"point_covariance", r.solve.marginal_point_covariance ? "marginal" : "given the poses"}}},
      {"removed_features", RemovedFeaturesJson(report)},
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
      << r.features.size() << " in map.csv: " << CountRefined(r) << " refined, " << CountRemoved(r)
      << " removed, " << CountKnown(r) << " known (fixed). Displacement of the refined ones: "
      << "rmse " << Significant(moved.rmse) << " m, median " << Significant(moved.median)
      << " m, max " << Significant(moved.max) << " m. Per feature: `" << kDisplacementCsvFile << "`.\n\n"
      << "Removed (not in the refined map.csv) when the rays span less than "
      << Significant(report.cleaning.min_triangulation_angle_deg) << " deg (parallax), the residuals' RMS exceeds "
      << Significant(report.cleaning.max_reprojection_rms_sigma) << " sigma (residuals), the largest marginal sigma exceeds "
      << Significant(report.cleaning.max_point_sigma_m) << " m (sigma), or fewer than smoother.min_observations "
      << "keyframes matched it (unobserved); after " << r.solve.solves << " solve(s). A feature "
      << "removed for its residuals left the problem after the solve given (the next one went "
      << "without it); the others stayed in it (0), free, so their bearings still constrain the poses"
      << (r.solve.marginal_point_covariance
              ? ""
              : "; the problem is rank-deficient: the sigma test had each point's covariance "
                "given the poses, which leaves out what loose poses add")
      << ".\n\n"
      << "| feature | reason | out after solve | observations | parallax [deg] | rms residual [sigma] | max residual [sigma] | sigma [m] | error before [m] |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  const std::map<std::int64_t, double> errors_before = MapErrors(report.before);
  for (const FeatureChange& f : r.features) {
    if (!f.removed) continue;
    const FeatureFigures figures = FiguresOf(f);
    out << "| " << f.id << " | " << RemovalReasonName(*f.removed) << " | " << f.removed_after_solve << " | "
        << f.observations << " | " << Significant(figures.parallax_deg) << " | "
        << Significant(figures.rms_residual_sigma) << " | " << Significant(figures.max_residual_sigma)
        << " | " << Significant(figures.sigma_m) << " | " << Significant(ErrorOf(errors_before, f.id))
        << " |\n";
  }
  if (!report.notes.empty()) {
    out << "\n## Notes\n\n";
    for (const std::string& note : report.notes) out << "- " << note << "\n";
  }
  writer.Commit();
}

}  // namespace mimic::tools::refine
