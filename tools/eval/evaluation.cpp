#include "tools/eval/evaluation.h"

#include <cmath>
#include <memory>

#include "core/camera.h"
#include "core/dataset.h"
#include "core/dataset_layout.h"
#include "core/error.h"
#include "core/number_format.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/scene.h"

namespace mimic::tools::eval {

namespace {

const char* const kRunMode = "run";
const char* const kFilesMode = "files";

void RequirePositive(double value, const std::string& flag) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw core::Error("flag --" + flag + ": must be positive, got " + core::FormatExact(value));
  }
}

void ValidateOptions(const EvalOptions& options) {
  if (options.association.max_difference_ns < 0) {
    throw core::Error("flag --max_time_difference_s: must not be negative");
  }
  for (const double d : options.rpe_distances_m) RequirePositive(d, "rpe_distances_m");
  for (const double d : options.rpe_time_deltas_s) RequirePositive(d, "rpe_time_deltas_s");
  if (!(options.up.norm() > 0.0)) throw core::Error("flag --up: the up axis must not be zero");
  if (!(options.consistency.confidence > 0.0 && options.consistency.confidence < 1.0)) {
    throw core::Error("flag --nees_confidence: must be between 0 and 1 (exclusive)");
  }
  RequirePositive(options.objects.max_match_distance_m, "object_match_distance_m");
  if (options.timing.bin_width_features < 1) {
    throw core::Error("flag --timing_bin_features: must be at least 1");
  }
}

struct Input {
  std::string source;
  std::string format;
  bool has_time = true;
  core::Trajectory poses;
};

// Association, alignment, APE and RPE of `estimate` against `reference`.
TrajectorySection CompareTrajectories(const Input& reference, const Input& estimate,
                                      core::AlignmentMethod method, const EvalOptions& options) {
  TrajectorySection section;
  section.reference_source = reference.source;
  section.estimate_source = estimate.source;
  section.reference_format = reference.format;
  section.estimate_format = estimate.format;
  section.reference_poses = reference.poses.size();
  section.estimate_poses = estimate.poses.size();
  section.reference_full = reference.poses;

  core::Association association;
  if (reference.has_time != estimate.has_time) {
    throw core::Error("formats do not match: " + estimate.source + " is " + estimate.format +
                      " and " + reference.source + " is " + reference.format +
                      "; a trajectory without time (KITTI) pairs only with another one");
  }
  if (!reference.has_time) {
    if (reference.poses.size() != estimate.poses.size()) {
      throw core::Error("KITTI trajectories pair by index, but " + estimate.source + " has " +
                        std::to_string(estimate.poses.size()) + " poses and " +
                        reference.source + " has " + std::to_string(reference.poses.size()));
    }
    association = core::AssociateByIndex(reference.poses.size(), estimate.poses.size());
    section.associated_by_index = true;
  } else {
    association = core::AssociateByTimestamp(reference.poses, estimate.poses, options.association);
    if (association.size() == 0) {
      throw core::Error("no overlapping timestamps: no pose of " + estimate.source +
                        " is within --max_time_difference_s=" +
                        core::FormatExact(core::NanosecondsToSeconds(options.association.max_difference_ns)) +
                        " s of a pose of " + reference.source);
    }
  }
  section.pairs = association.size();
  const core::Trajectory reference_matched = core::SelectReference(reference.poses, association);
  const core::Trajectory estimate_matched = core::SelectEstimate(estimate.poses, association);
  try {
    section.ape = ComputeAbsoluteError(reference_matched, estimate_matched, method, options.up);
  } catch (const core::Error& e) {
    throw core::Error(estimate.source + " against " + reference.source + ": " + e.what() +
                      " (flag --align=" + core::AlignmentMethodName(method) + ")");
  }
  const core::Trajectory& estimate_aligned = section.ape.estimate_aligned;
  for (const double delta_m : options.rpe_distances_m) {
    section.rpe.push_back(ComputeRelativeError(reference_matched, estimate_aligned,
                                               PairsByPathDistance(estimate_aligned, delta_m),
                                               DeltaUnit::kMeters, delta_m));
  }
  if (reference.has_time) {
    for (const double delta_s : options.rpe_time_deltas_s) {
      const core::Timestamp_ns delta_ns = core::SecondsToNanoseconds(delta_s);
      section.rpe.push_back(ComputeRelativeError(reference_matched, estimate_aligned,
                                                 PairsByTimeDelta(estimate_aligned, delta_ns),
                                                 DeltaUnit::kSeconds, delta_s));
    }
  }
  return section;
}

void NoteEmptyRpe(EvalReport* report) {
  if (!report->trajectory) return;
  for (const RelativeError& rpe : report->trajectory->rpe) {
    if (rpe.pairs.empty()) {
      report->notes.push_back("RPE over " + core::FormatExact(rpe.delta) + " " + DeltaUnitName(rpe.unit) +
                              ": no pair (the trajectory is shorter than the delta)");
    }
  }
}

EvalReport EvaluateFiles(const EvalOptions& options) {
  EvalReport report;
  report.mode = kFilesMode;
  report.options = options;
  report.alignment = options.alignment.value_or(core::AlignmentMethod::kSe3);
  const LoadedTrajectory reference = LoadTrajectory(options.reference_file, options.reference_format);
  const LoadedTrajectory estimate = LoadTrajectory(options.estimate_file, options.estimate_format);
  const Input reference_input{reference.path, TrajectoryFormatName(reference.format),
                              reference.has_time(), reference.poses};
  const Input estimate_input{estimate.path, TrajectoryFormatName(estimate.format),
                             estimate.has_time(), estimate.poses};
  report.trajectory = CompareTrajectories(reference_input, estimate_input, report.alignment, options);
  report.S_RE = report.trajectory->ape.S_RE;
  report.estimate_aligned = core::ApplyAlignment(report.S_RE, estimate.poses);
  report.notes.push_back("file mode: markers, known objects, consistency and timing need a run folder");
  NoteEmptyRpe(&report);
  return report;
}

// The map against the scene of --scenario (throws core::Error naming the flag and the file
// when the scenario does not load, when its camera's resolution is not the dataset's, or when
// there is no ground truth to cast rays from).
MapAccuracy EvaluateMap(const EvalOptions& options, const core::Dataset& dataset,
                        const core::Trajectory& ground_truth, const RunFolder& run,
                        const core::Similarity3& S_RE, const std::string& map_source,
                        const std::string& ground_truth_source) {
  const std::string flag = "flag --scenario " + options.scenario_file + ": ";
  simulate::Scenario scenario;
  try {
    scenario = simulate::LoadScenario(options.scenario_file);
  } catch (const core::Error& e) {
    throw core::Error(flag + e.what());
  }
  if (ground_truth.empty()) {
    throw core::Error(flag + "the map's true points need the ground truth, but " +
                      ground_truth_source + " is missing");
  }
  // The seed only paints the textures; the geometry, all that ray casting needs, is the
  // scenario's.
  const simulate::Scene scene(scenario.scene, scenario.seed);
  // The rays go through the scenario's camera, the one the frames were rendered with: a
  // fault scenario records a different calibration in cam0/sensor.yaml (faults:
  // camera_focal_scale), and rays through that one would miss the points the pixels show.
  if (scenario.camera.width_px != dataset.camera.width_px ||
      scenario.camera.height_px != dataset.camera.height_px) {
    throw core::Error(flag + "its camera is " + std::to_string(scenario.camera.width_px) + "x" +
                      std::to_string(scenario.camera.height_px) + " px, the dataset's " +
                      std::to_string(dataset.camera.width_px) + "x" +
                      std::to_string(dataset.camera.height_px) + " px: not this dataset's scenario");
  }
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(scenario.camera);
  MapAccuracy accuracy = ComputeMapAccuracy(scene, *camera, ground_truth, run.trajectory, run.map,
                                            S_RE, map_source);
  accuracy.scenario_file = options.scenario_file;
  return accuracy;
}

EvalReport EvaluateRun(const EvalOptions& options) {
  EvalReport report;
  report.mode = kRunMode;
  report.options = options;
  report.alignment = options.alignment.value_or(core::AlignmentMethod::kNone);
  const RunFolderLayout run_layout(options.run_dir);
  const RunFolder run = ReadRunFolder(options.run_dir);
  const core::Dataset dataset = core::LoadDataset(options.dataset_dir);
  const core::DatasetLayout dataset_layout(options.dataset_dir);

  core::Trajectory ground_truth;
  if (dataset.has_ground_truth()) {
    ground_truth = core::PosesOf(dataset.ground_truth);
    if (options.ground_truth_frame == GroundTruthFrame::kBody) {
      ground_truth = InterfacePosesFromBody(ground_truth, dataset.camera.T_BS);
    }
    const Input reference{dataset_layout.GroundTruthCsv(), "euroc", true, ground_truth};
    const Input estimate{run_layout.Trajectory(), "tum", true, run.trajectory};
    report.trajectory = CompareTrajectories(reference, estimate, report.alignment, options);
    report.S_RE = report.trajectory->ape.S_RE;
  } else {
    if (report.alignment != core::AlignmentMethod::kNone) {
      throw core::Error("flag --align=" + core::AlignmentMethodName(report.alignment) +
                        " needs ground truth, but " + dataset_layout.GroundTruthCsv() +
                        " is missing");
    }
    report.notes.push_back("no ground truth (" + dataset_layout.GroundTruthCsv() +
                           "): no trajectory error or consistency");
  }
  report.estimate_aligned = core::ApplyAlignment(report.S_RE, run.trajectory);

  report.marker_map = dataset.markers;
  if (!dataset.marker_events.empty()) {
    report.markers = ComputeMarkerTable(dataset.marker_events, dataset.markers,
                                        report.estimate_aligned, options.marker_max_difference_ns,
                                        dataset_layout.MarkerEventsCsv());
  } else {
    report.notes.push_back("no marker events (" + dataset_layout.MarkerEventsCsv() + "): no marker table");
  }
  if (!dataset.markers.objects.empty()) {
    report.known_objects = ComputeKnownObjects(dataset.markers.objects, run.map, report.S_RE, options.objects);
  } else {
    report.notes.push_back("no known objects (" + dataset_layout.MarkerMapYaml() + "): no mapping check");
  }
  if (!options.scenario_file.empty()) {
    report.map_accuracy = EvaluateMap(options, dataset, ground_truth, run, report.S_RE,
                                      run_layout.Map(), dataset_layout.GroundTruthCsv());
    if (report.map_accuracy->no_pixel > 0) {
      report.notes.push_back(std::to_string(report.map_accuracy->no_pixel) + " features of " +
                             run_layout.Map() + " have no u0, v0 (written before they were "
                             "recorded): left out of the map accuracy");
    }
  }
  if (run.pose_covariance && !ground_truth.empty()) {
    ConsistencyOptions consistency = options.consistency;
    consistency.max_ground_truth_difference_ns = options.association.max_difference_ns;
    report.consistency = ComputeConsistency(ground_truth, run.trajectory, *run.pose_covariance,
                                            report.S_RE, consistency);
  } else if (!run.pose_covariance) {
    report.notes.push_back("no pose covariance (" + run_layout.PoseCovariance() + "): no NEES");
  }
  report.timing = ComputeTimingTable(run.timing, options.timing);
  report.timing_frames = run.timing;
  NoteEmptyRpe(&report);
  return report;
}

}  // namespace

core::Trajectory InterfacePosesFromBody(const core::Trajectory& body_poses,
                                        const Eigen::Isometry3d& T_BC) {
  // C (OpenCV optical) and I (Davison) share the optical axis; x and y are flipped.
  Eigen::Isometry3d T_CI = Eigen::Isometry3d::Identity();
  T_CI.linear() = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  const Eigen::Isometry3d T_BI = T_BC * T_CI;
  const Eigen::Quaterniond q_BI(T_BI.linear());
  core::Trajectory interface_poses;
  interface_poses.reserve(body_poses.size());
  for (const core::StampedPose& body : body_poses) {
    core::StampedPose pose;
    pose.t_ns = body.t_ns;
    pose.p_RB = body.p_RB + body.q_RB * T_BI.translation();
    pose.q_RB = (body.q_RB * q_BI).normalized();
    interface_poses.push_back(pose);
  }
  return interface_poses;
}

EvalReport Evaluate(const EvalOptions& options) {
  ValidateOptions(options);
  const bool files = !options.estimate_file.empty() || !options.reference_file.empty();
  if (options.run_mode() == files) {
    throw core::Error("give either --run and --dataset, or --estimate and --reference");
  }
  if (options.run_mode()) {
    if (options.dataset_dir.empty()) throw core::Error("flag --dataset is required with --run");
    return EvaluateRun(options);
  }
  if (!options.scenario_file.empty()) {
    throw core::Error("flag --scenario " + options.scenario_file +
                      ": the map accuracy needs a run folder (--run and --dataset)");
  }
  if (options.estimate_file.empty()) throw core::Error("flag --estimate is required with --reference");
  if (options.reference_file.empty()) throw core::Error("flag --reference is required with --estimate");
  return EvaluateFiles(options);
}

}  // namespace mimic::tools::eval
