#include <utility>
#include <vector>

#include "tools/common/json_file.h"
#include "tools/eval/report_files.h"
#include "tools/eval/statistics_json.h"

namespace mimic::tools::eval {

namespace {

Json Vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

std::vector<double> RelativeSeconds(const core::Trajectory& poses) {
  std::vector<double> t_s;
  for (const core::StampedPose& pose : poses) {
    t_s.push_back(core::NanosecondsToSeconds(pose.t_ns - poses.front().t_ns));
  }
  return t_s;
}

void AddInputsAndOptions(const EvalReport& report, Json* json) {
  const EvalOptions& o = report.options;
  Json& inputs = (*json)["inputs"] = Json::object();
  if (report.options.run_mode()) {
    inputs["run"] = o.run_dir;
    inputs["dataset"] = o.dataset_dir;
    inputs["ground_truth_frame"] = o.ground_truth_frame == GroundTruthFrame::kBody ? "body" : "interface";
    if (!o.scenario_file.empty()) inputs["scenario"] = o.scenario_file;
  } else {
    inputs["estimate"] = o.estimate_file;
    inputs["reference"] = o.reference_file;
  }
  (*json)["options"] = {
      {"alignment", core::AlignmentMethodName(report.alignment)},
      {"up", Vector(o.up)},
      {"max_time_difference_s", core::NanosecondsToSeconds(o.association.max_difference_ns)},
      {"estimate_time_offset_s", core::NanosecondsToSeconds(o.association.estimate_offset_ns)},
      {"rpe_distances_m", o.rpe_distances_m},
      {"rpe_time_deltas_s", o.rpe_time_deltas_s},
      {"marker_max_time_difference_s", core::NanosecondsToSeconds(o.marker_max_difference_ns)},
      {"nees_confidence", o.consistency.confidence},
      {"object_match_distance_m", o.objects.max_match_distance_m},
      {"timing_bin_features", o.timing.bin_width_features}};
  Json R_RE = Json::array();
  for (int row = 0; row < 3; ++row) R_RE.push_back(Vector(report.S_RE.R_RE.row(row).transpose()));
  (*json)["alignment"] = {{"method", core::AlignmentMethodName(report.alignment)},
                          {"scale", report.S_RE.scale},
                          {"R_RE", R_RE},
                          {"t_RE_m", Vector(report.S_RE.t_RE)}};
}

Json TrajectoryJson(const TrajectorySection& t) {
  Json per_pair = Json::object();
  if (!t.associated_by_index) per_pair["t_s"] = RelativeSeconds(t.ape.reference);
  per_pair["translation_m"] = t.ape.translation_m;
  per_pair["rotation_deg"] = t.ape.rotation_deg;
  Json rpe = Json::array();
  for (const RelativeError& r : t.rpe) {
    rpe.push_back({{"delta", r.delta},
                   {"unit", DeltaUnitName(r.unit)},
                   {"pairs", r.pairs.size()},
                   {"translation_m", StatisticsJson(r.translation)},
                   {"rotation_deg", StatisticsJson(r.rotation)}});
  }
  return {
      {"reference",
       {{"source", t.reference_source}, {"format", t.reference_format}, {"poses", t.reference_poses}}},
      {"estimate",
       {{"source", t.estimate_source}, {"format", t.estimate_format}, {"poses", t.estimate_poses}}},
      {"association", {{"by", t.associated_by_index ? "index" : "timestamp"}, {"pairs", t.pairs}}},
      {"ape",
       {{"translation_m", StatisticsJson(t.ape.translation)},
        {"rotation_deg", StatisticsJson(t.ape.rotation)},
        {"per_pair", per_pair}}},
      {"rpe", rpe}};
}

Json MarkersJson(const MarkerTable& table) {
  Json rows = Json::array();
  for (const MarkerRow& row : table.rows) {
    Json r = {{"t_ns", row.t_ns},
              {"marker_id", row.marker_id},
              {"has_estimate", row.has_estimate},
              {"frame", static_cast<std::int64_t>(row.frame)},
              {"true_xz_m", Vector(row.true_xz_m)}};
    if (row.has_estimate) {
      r["estimated_xz_m"] = Vector(row.estimated_xz_m);
      r["error_xz_m"] = Vector(row.error_xz_m);
      r["horizontal_error_m"] = row.horizontal_error_m;
    }
    rows.push_back(r);
  }
  return {{"rows", rows}, {"horizontal_error_m", StatisticsJson(table.horizontal_error)}};
}

Json KnownObjectsJson(const std::vector<KnownObjectRow>& rows) {
  Json objects = Json::array();
  for (const KnownObjectRow& row : rows) {
    Json o = {{"name", row.name}, {"true_W_m", Vector(row.p_true_W_m)}, {"match", ObjectMatchName(row.match)}};
    if (row.match != ObjectMatch::kNone) {
      o["feature_id"] = row.feature_id;
      o["promoted_frame"] = row.promoted_frame;
      o["at_promotion_W_m"] = Vector(row.p_at_promotion_W_m);
      o["error_at_promotion_m"] = row.error_at_promotion_m;
      o["final_W_m"] = Vector(row.p_final_W_m);
      o["error_final_m"] = row.error_final_m;
      o["final_sigma_m"] = row.final_sigma_m;
    }
    objects.push_back(o);
  }
  return objects;
}

Json MapAccuracyJson(const MapAccuracy& map) {
  Json per_feature = Json::array();
  for (const MapPointError& point : map.points) {
    per_feature.push_back({{"feature_id", point.feature_id},
                           {"first_frame", point.first_frame},
                           {"first_uv_px", Vector(point.first_uv_px)},
                           {"surface", point.surface},
                           {"at_surface_boundary", point.at_surface_boundary},
                           {"true_W_m", Vector(point.p_true_W_m)},
                           {"estimated_W_m", Vector(point.p_estimated_W_m)},
                           {"error_m", point.error_m}});
  }
  return {{"scenario", map.scenario_file},
          {"features", map.features},
          {"known_excluded", map.known_excluded},
          {"no_pixel", map.no_pixel},
          {"no_ground_truth", map.no_ground_truth},
          {"no_hit", map.no_hit},
          {"at_surface_boundary", map.at_surface_boundary},
          {"error_m", StatisticsJson(map.error_m)},
          {"per_feature", per_feature}};
}

Json ConsistencyJson(const ConsistencyResult& c) {
  std::vector<double> t_s, position, orientation;
  for (const NeesSample& s : c.samples) {
    t_s.push_back(core::NanosecondsToSeconds(s.t_ns - c.samples.front().t_ns));
    position.push_back(s.position);
    orientation.push_back(s.orientation);
  }
  return {{"dof", c.bounds.dof},
          {"confidence", c.bounds.confidence},
          {"lower_bound", c.bounds.lower},
          {"upper_bound", c.bounds.upper},
          {"covariance_rows", c.rows},
          {"frames", c.samples.size()},
          {"skipped_unmatched", c.skipped_unmatched},
          {"skipped_singular", c.skipped_singular},
          {"position_nees", StatisticsJson(c.position)},
          {"orientation_nees", StatisticsJson(c.orientation)},
          {"position_fraction_inside", c.position_fraction_inside},
          {"orientation_fraction_inside", c.orientation_fraction_inside},
          {"per_frame", {{"t_s", t_s}, {"position", position}, {"orientation", orientation}}}};
}

Json TimingJson(const TimingTable& t) {
  Json stages = Json::array();
  for (std::size_t s = 0; s < t.stage_names.size(); ++s) {
    stages.push_back({{"name", t.stage_names[s]}, {"mean_ms", t.mean_stage_ms[s]}});
  }
  Json bins = Json::array();
  for (const TimingBin& bin : t.bins) {
    bins.push_back({{"min_features", bin.min_features},
                    {"max_features", bin.max_features},
                    {"frames", bin.frames},
                    {"mean_features", bin.mean_features},
                    {"total_ms", StatisticsJson(bin.total_ms)},
                    {"rate_hz", bin.rate_hz}});
  }
  const Json fit = t.has_fit ? Json{{"intercept_ms", t.fit_intercept_ms},
                                    {"slope_ms_per_feature", t.fit_slope_ms_per_feature}}
                             : Json(nullptr);
  return {{"total_ms", StatisticsJson(t.total_ms)}, {"stages", stages}, {"fit", fit}, {"bins", bins}};
}

}  // namespace

void WriteReportJson(const EvalReport& report, const std::string& path) {
  Json json = {{"tool", "mimic_eval"}, {"mode", report.mode}};
  AddInputsAndOptions(report, &json);
  if (report.trajectory) json["trajectory"] = TrajectoryJson(*report.trajectory);
  if (report.markers) json["markers"] = MarkersJson(*report.markers);
  if (report.known_objects) json["known_objects"] = KnownObjectsJson(*report.known_objects);
  if (report.map_accuracy) json["map_accuracy"] = MapAccuracyJson(*report.map_accuracy);
  if (report.consistency) json["consistency"] = ConsistencyJson(*report.consistency);
  if (report.timing) json["timing"] = TimingJson(*report.timing);
  json["notes"] = report.notes;
  WriteJsonFile(path, std::move(json));
}

}  // namespace mimic::tools::eval
