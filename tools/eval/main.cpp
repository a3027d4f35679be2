// mimic_eval: compares a run with its dataset's ground truth (floor markers, known objects,
// trajectory, consistency, timing), or two trajectory files with each other, and writes a
// report folder (report.json, report.md, PNG plots). docs/eval.md has the details.
//
//   mimic_eval --run RUN --dataset DIR --out REPORT_DIR [--align none|se3|sim3|posyaw]
//              [--scenario configs/scenarios/NAME.yaml]
//   mimic_eval --estimate FILE --reference FILE --out REPORT_DIR [--align ...]
//
// Exit status: 0 when the report was written; 2 on bad input (a flag missing or wrong, a file
// missing or malformed, formats that do not match, no overlapping timestamps), in which case
// no report folder is left behind.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <exception>
#include <iostream>
#include <string>

#include "core/error.h"
#include "core/time.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/eval/command_line.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/report_files.h"

DEFINE_string(run, "", "Run folder written by mimic_teleop (docs/run-folder.md).");
DEFINE_string(dataset, "", "Dataset folder of the run (ground truth, markers.csv, markers.yaml).");
DEFINE_string(estimate, "", "Estimated trajectory file (file mode).");
DEFINE_string(reference, "", "Reference trajectory file (file mode).");
DEFINE_string(estimate_format, "auto", "Format of --estimate: auto, tum, kitti or euroc.");
DEFINE_string(reference_format, "auto", "Format of --reference: auto, tum, kitti or euroc.");
DEFINE_string(out, "", "Report folder to write (replaced if it exists).");
DEFINE_string(align, "",
              "Alignment of the estimate onto the reference: none, se3, sim3 or posyaw. "
              "Default: none with --run (W is defined by the known features), se3 with files.");
DEFINE_string(up, "",
              "Gravity (up) axis of the reference frame for posyaw and the top-down plot: "
              "x, y, z, -x, -y or -z. Default: y with --run (mimic's W), z with files (TUM, "
              "EuRoC); use -y for KITTI.");
DEFINE_string(ground_truth_frame, "interface",
              "What the dataset's ground truth is the pose of: interface (mimic's datasets) or "
              "body (EuRoC's IMU; converted with cam0's T_BS).");
DEFINE_double(max_time_difference_s, 0.01,
              "Largest time difference for associating poses by timestamp (evo's default).");
DEFINE_double(time_offset_s, 0.0, "Offset added to the estimate's timestamps before association.");
DEFINE_string(rpe_distances_m, "1,2,5", "Relative pose error path distances [m], comma-separated.");
DEFINE_string(rpe_time_deltas_s, "1", "Relative pose error time deltas [s], comma-separated.");
DEFINE_double(marker_max_time_difference_s, 0.05,
              "Largest time between a marker event and the camera frame taken for it.");
DEFINE_double(nees_confidence, 0.95, "Probability inside the per-frame NEES chi-square bounds.");
DEFINE_double(object_match_distance_m, 1.0,
              "Largest distance of the map feature taken for a known object (when not tagged).");
DEFINE_int32(timing_bin_features, 5, "Map sizes per row of the timing table.");
DEFINE_string(scenario, "",
              "Scenario the dataset was simulated from (configs/scenarios/*.yaml): adds the map's "
              "accuracy against the scene (run mode; needs map.csv's u0, v0 and ground truth).");

namespace {

using mimic::core::Error;
namespace eval = mimic::tools::eval;

Eigen::Vector3d ParseUpAxis(const std::string& text) {
  const bool negative = !text.empty() && text[0] == '-';
  const std::string axis = negative ? text.substr(1) : text;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  if (axis == "x") {
    up = Eigen::Vector3d::UnitX();
  } else if (axis == "y") {
    up = Eigen::Vector3d::UnitY();
  } else if (axis == "z") {
    up = Eigen::Vector3d::UnitZ();
  } else {
    throw Error("flag --up: '" + text + "' is not one of x, y, z, -x, -y, -z");
  }
  return negative ? Eigen::Vector3d(-up) : up;
}

template <typename Parse>
auto ParseFlag(const std::string& flag, const std::string& text, const Parse& parse) {
  try {
    return parse(text);
  } catch (const Error& e) {
    throw Error("flag --" + flag + ": " + e.what());
  }
}

eval::EvalOptions OptionsFromFlags() {
  eval::EvalOptions options;
  options.run_dir = FLAGS_run;
  options.dataset_dir = FLAGS_dataset;
  options.scenario_file = FLAGS_scenario;
  options.estimate_file = FLAGS_estimate;
  options.reference_file = FLAGS_reference;
  options.estimate_format = ParseFlag("estimate_format", FLAGS_estimate_format, eval::ParseTrajectoryFormat);
  options.reference_format = ParseFlag("reference_format", FLAGS_reference_format, eval::ParseTrajectoryFormat);
  if (!FLAGS_align.empty()) {
    options.alignment = ParseFlag("align", FLAGS_align, mimic::core::ParseAlignmentMethod);
  }
  const bool run_mode = !FLAGS_run.empty();
  options.up = ParseUpAxis(FLAGS_up.empty() ? (run_mode ? "y" : "z") : FLAGS_up);
  if (FLAGS_ground_truth_frame == "interface") {
    options.ground_truth_frame = eval::GroundTruthFrame::kInterface;
  } else if (FLAGS_ground_truth_frame == "body") {
    options.ground_truth_frame = eval::GroundTruthFrame::kBody;
  } else {
    throw Error("flag --ground_truth_frame: '" + FLAGS_ground_truth_frame +
                "' is not one of interface, body");
  }
  if (!(FLAGS_max_time_difference_s >= 0.0)) {
    throw Error("flag --max_time_difference_s: must not be negative");
  }
  if (!(FLAGS_marker_max_time_difference_s >= 0.0)) {
    throw Error("flag --marker_max_time_difference_s: must not be negative");
  }
  options.association.max_difference_ns = mimic::core::SecondsToNanoseconds(FLAGS_max_time_difference_s);
  options.association.estimate_offset_ns = mimic::core::SecondsToNanoseconds(FLAGS_time_offset_s);
  options.rpe_distances_m = eval::ParseNumberList(FLAGS_rpe_distances_m, "rpe_distances_m");
  options.rpe_time_deltas_s = eval::ParseNumberList(FLAGS_rpe_time_deltas_s, "rpe_time_deltas_s");
  options.marker_max_difference_ns = mimic::core::SecondsToNanoseconds(FLAGS_marker_max_time_difference_s);
  options.consistency.confidence = FLAGS_nees_confidence;
  options.objects.max_match_distance_m = FLAGS_object_match_distance_m;
  options.timing.bin_width_features = FLAGS_timing_bin_features;
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (const auto status = mimic::tools::ParseFlags(
          "compares a run or a trajectory with ground truth and writes a report\n"
          "  mimic_eval --run RUN --dataset DIR --out REPORT_DIR [--align none|se3|sim3|posyaw]\n"
          "             [--scenario SCENARIO.yaml]\n"
          "  mimic_eval --estimate FILE --reference FILE --out REPORT_DIR [--align ...]",
          &argc, &argv)) {
    return *status;
  }
  try {
    if (FLAGS_out.empty()) throw Error("flag --out is required (the report folder to write)");
    const eval::EvalOptions options = OptionsFromFlags();
    const eval::EvalReport report = eval::Evaluate(options);
    eval::WriteReport(report, FLAGS_out);
    if (report.trajectory) {
      const auto& ape = report.trajectory->ape.translation;
      LOG(INFO) << "APE translation (" << mimic::core::AlignmentMethodName(report.alignment)
                << ", " << report.trajectory->pairs << " pairs): rmse " << ape.rmse << " m, mean "
                << ape.mean << " m, max " << ape.max << " m";
    }
    if (report.markers) {
      LOG(INFO) << "marker horizontal error: rmse " << report.markers->horizontal_error.rmse
                << " m over " << report.markers->horizontal_error.count << " markers";
    }
    if (report.map_accuracy) {
      const auto& map = *report.map_accuracy;
      LOG(INFO) << "map point error: rmse " << map.error_m.rmse << " m, median " << map.error_m.median
                << " m, max " << map.error_m.max << " m over " << map.error_m.count << " features ("
                << map.no_hit << " without a hit, " << map.known_excluded << " known left out)";
    }
    for (const std::string& note : report.notes) LOG(INFO) << "note: " << note;
    LOG(INFO) << "report written to " << FLAGS_out;
  } catch (const Error& e) {
    LOG(ERROR) << e.what();
    return mimic::tools::kExitBadInput;
  } catch (const std::exception& e) {
    // A failure that is not about the input (out of memory, a bug): still no partial report,
    // since WriteReport only renames a complete folder into place.
    LOG(ERROR) << "internal error: " << e.what();
    return mimic::tools::kExitFailure;
  }
  return mimic::tools::kExitOk;
}
