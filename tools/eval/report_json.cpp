#include <fstream>

#include "core/error.h"
#include "core/text_table.h"
#include "tools/eval/json_writer.h"
#include "tools/eval/report_files.h"
#include "tools/eval/statistics_json.h"

namespace mimic::tools::eval {

namespace {

void WriteVector(JsonWriter& json, const std::string& key, const Eigen::VectorXd& v) {
  json.NumberArray(key, std::vector<double>(v.data(), v.data() + v.size()));
}

std::vector<double> RelativeSeconds(const core::Trajectory& poses) {
  std::vector<double> t_s;
  for (const core::StampedPose& pose : poses) {
    t_s.push_back(core::NanosecondsToSeconds(pose.t_ns - poses.front().t_ns));
  }
  return t_s;
}

void WriteInputsAndOptions(JsonWriter& json, const EvalReport& report) {
  const EvalOptions& o = report.options;
  json.Key("inputs");
  json.BeginObject();
  if (report.options.run_mode()) {
    json.Field("run", o.run_dir);
    json.Field("dataset", o.dataset_dir);
    json.Field("ground_truth_frame",
               o.ground_truth_frame == GroundTruthFrame::kBody ? "body" : "interface");
    if (!o.scenario_file.empty()) json.Field("scenario", o.scenario_file);
  } else {
    json.Field("estimate", o.estimate_file);
    json.Field("reference", o.reference_file);
  }
  json.EndObject();
  json.Key("options");
  json.BeginObject();
  json.Field("alignment", core::AlignmentMethodName(report.alignment));
  WriteVector(json, "up", o.up);
  json.Field("max_time_difference_s", core::NanosecondsToSeconds(o.association.max_difference_ns));
  json.Field("estimate_time_offset_s", core::NanosecondsToSeconds(o.association.estimate_offset_ns));
  json.NumberArray("rpe_distances_m", o.rpe_distances_m);
  json.NumberArray("rpe_time_deltas_s", o.rpe_time_deltas_s);
  json.Field("marker_max_time_difference_s", core::NanosecondsToSeconds(o.marker_max_difference_ns));
  json.Field("nees_confidence", o.consistency.confidence);
  json.Field("object_match_distance_m", o.objects.max_match_distance_m);
  json.Field("timing_bin_features", o.timing.bin_width_features);
  json.EndObject();
  json.Key("alignment");
  json.BeginObject();
  json.Field("method", core::AlignmentMethodName(report.alignment));
  json.Field("scale", report.S_RE.scale);
  json.Key("R_RE");
  json.BeginArray();
  for (int row = 0; row < 3; ++row) {
    json.BeginArray();
    for (int col = 0; col < 3; ++col) json.Number(report.S_RE.R_RE(row, col));
    json.EndArray();
  }
  json.EndArray();
  WriteVector(json, "t_RE_m", report.S_RE.t_RE);
  json.EndObject();
}

void WriteTrajectory(JsonWriter& json, const TrajectorySection& t) {
  json.Key("trajectory");
  json.BeginObject();
  json.Key("reference");
  json.BeginObject();
  json.Field("source", t.reference_source);
  json.Field("format", t.reference_format);
  json.Field("poses", t.reference_poses);
  json.EndObject();
  json.Key("estimate");
  json.BeginObject();
  json.Field("source", t.estimate_source);
  json.Field("format", t.estimate_format);
  json.Field("poses", t.estimate_poses);
  json.EndObject();
  json.Key("association");
  json.BeginObject();
  json.Field("by", t.associated_by_index ? "index" : "timestamp");
  json.Field("pairs", t.pairs);
  json.EndObject();
  json.Key("ape");
  json.BeginObject();
  WriteStatistics(json, "translation_m", t.ape.translation);
  WriteStatistics(json, "rotation_deg", t.ape.rotation);
  json.Key("per_pair");
  json.BeginObject();
  if (!t.associated_by_index) json.NumberArray("t_s", RelativeSeconds(t.ape.reference));
  json.NumberArray("translation_m", t.ape.translation_m);
  json.NumberArray("rotation_deg", t.ape.rotation_deg);
  json.EndObject();
  json.EndObject();
  json.Key("rpe");
  json.BeginArray();
  for (const RelativeError& rpe : t.rpe) {
    json.BeginObject();
    json.Field("delta", rpe.delta);
    json.Field("unit", DeltaUnitName(rpe.unit));
    json.Field("pairs", rpe.pairs.size());
    WriteStatistics(json, "translation_m", rpe.translation);
    WriteStatistics(json, "rotation_deg", rpe.rotation);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

void WriteMarkers(JsonWriter& json, const MarkerTable& table) {
  json.Key("markers");
  json.BeginObject();
  json.Key("rows");
  json.BeginArray();
  for (const MarkerRow& row : table.rows) {
    json.BeginObject();
    json.Field("t_ns", row.t_ns);
    json.Field("marker_id", row.marker_id);
    json.Field("has_estimate", row.has_estimate);
    json.Field("frame", static_cast<std::int64_t>(row.frame));
    WriteVector(json, "true_xz_m", row.true_xz_m);
    if (row.has_estimate) {
      WriteVector(json, "estimated_xz_m", row.estimated_xz_m);
      WriteVector(json, "error_xz_m", row.error_xz_m);
      json.Field("horizontal_error_m", row.horizontal_error_m);
    }
    json.EndObject();
  }
  json.EndArray();
  WriteStatistics(json, "horizontal_error_m", table.horizontal_error);
  json.EndObject();
}

void WriteKnownObjects(JsonWriter& json, const std::vector<KnownObjectRow>& rows) {
  json.Key("known_objects");
  json.BeginArray();
  for (const KnownObjectRow& row : rows) {
    json.BeginObject();
    json.Field("name", row.name);
    WriteVector(json, "true_W_m", row.p_true_W_m);
    json.Field("match", ObjectMatchName(row.match));
    if (row.match != ObjectMatch::kNone) {
      json.Field("feature_id", row.feature_id);
      json.Field("promoted_frame", row.promoted_frame);
      WriteVector(json, "at_promotion_W_m", row.p_at_promotion_W_m);
      json.Field("error_at_promotion_m", row.error_at_promotion_m);
      WriteVector(json, "final_W_m", row.p_final_W_m);
      json.Field("error_final_m", row.error_final_m);
      json.Field("final_sigma_m", row.final_sigma_m);
    }
    json.EndObject();
  }
  json.EndArray();
}

void WriteMapAccuracy(JsonWriter& json, const MapAccuracy& map) {
  json.Key("map_accuracy");
  json.BeginObject();
  json.Field("scenario", map.scenario_file);
  json.Field("features", map.features);
  json.Field("known_excluded", map.known_excluded);
  json.Field("no_pixel", map.no_pixel);
  json.Field("no_ground_truth", map.no_ground_truth);
  json.Field("no_hit", map.no_hit);
  json.Field("at_surface_boundary", map.at_surface_boundary);
  WriteStatistics(json, "error_m", map.error_m);
  json.Key("per_feature");
  json.BeginArray();
  for (const MapPointError& point : map.points) {
    json.BeginObject();
    json.Field("feature_id", point.feature_id);
    json.Field("first_frame", point.first_frame);
    WriteVector(json, "first_uv_px", point.first_uv_px);
    json.Field("surface", point.surface);
    json.Field("at_surface_boundary", point.at_surface_boundary);
    WriteVector(json, "true_W_m", point.p_true_W_m);
    WriteVector(json, "estimated_W_m", point.p_estimated_W_m);
    json.Field("error_m", point.error_m);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

void WriteConsistency(JsonWriter& json, const ConsistencyResult& c) {
  json.Key("consistency");
  json.BeginObject();
  json.Field("dof", c.bounds.dof);
  json.Field("confidence", c.bounds.confidence);
  json.Field("lower_bound", c.bounds.lower);
  json.Field("upper_bound", c.bounds.upper);
  json.Field("covariance_rows", c.rows);
  json.Field("frames", c.samples.size());
  json.Field("skipped_unmatched", c.skipped_unmatched);
  json.Field("skipped_singular", c.skipped_singular);
  WriteStatistics(json, "position_nees", c.position);
  WriteStatistics(json, "orientation_nees", c.orientation);
  json.Field("position_fraction_inside", c.position_fraction_inside);
  json.Field("orientation_fraction_inside", c.orientation_fraction_inside);
  std::vector<double> t_s, position, orientation;
  for (const NeesSample& s : c.samples) {
    t_s.push_back(core::NanosecondsToSeconds(s.t_ns - c.samples.front().t_ns));
    position.push_back(s.position);
    orientation.push_back(s.orientation);
  }
  json.Key("per_frame");
  json.BeginObject();
  json.NumberArray("t_s", t_s);
  json.NumberArray("position", position);
  json.NumberArray("orientation", orientation);
  json.EndObject();
  json.EndObject();
}

void WriteTiming(JsonWriter& json, const TimingTable& t) {
  json.Key("timing");
  json.BeginObject();
  WriteStatistics(json, "total_ms", t.total_ms);
  json.Key("stages");
  json.BeginArray();
  for (std::size_t s = 0; s < t.stage_names.size(); ++s) {
    json.BeginObject();
    json.Field("name", t.stage_names[s]);
    json.Field("mean_ms", t.mean_stage_ms[s]);
    json.EndObject();
  }
  json.EndArray();
  json.Key("fit");
  if (t.has_fit) {
    json.BeginObject();
    json.Field("intercept_ms", t.fit_intercept_ms);
    json.Field("slope_ms_per_feature", t.fit_slope_ms_per_feature);
    json.EndObject();
  } else {
    json.Null();
  }
  json.Key("bins");
  json.BeginArray();
  for (const TimingBin& bin : t.bins) {
    json.BeginObject();
    json.Field("min_features", bin.min_features);
    json.Field("max_features", bin.max_features);
    json.Field("frames", bin.frames);
    json.Field("mean_features", bin.mean_features);
    WriteStatistics(json, "total_ms", bin.total_ms);
    json.Field("rate_hz", bin.rate_hz);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

}  // namespace

void WriteReportJson(const EvalReport& report, const std::string& path) {
  core::AtomicFileWriter writer(path);
  JsonWriter json(writer.stream());
  json.BeginObject();
  json.Field("tool", "mimic_eval");
  json.Field("mode", report.mode);
  WriteInputsAndOptions(json, report);
  if (report.trajectory) WriteTrajectory(json, *report.trajectory);
  if (report.markers) WriteMarkers(json, *report.markers);
  if (report.known_objects) WriteKnownObjects(json, *report.known_objects);
  if (report.map_accuracy) WriteMapAccuracy(json, *report.map_accuracy);
  if (report.consistency) WriteConsistency(json, *report.consistency);
  if (report.timing) WriteTiming(json, *report.timing);
  json.Key("notes");
  json.BeginArray();
  for (const std::string& note : report.notes) json.String(note);
  json.EndArray();
  json.EndObject();
  writer.Commit();
}

}  // namespace mimic::tools::eval
