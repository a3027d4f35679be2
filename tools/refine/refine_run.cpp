#include "tools/refine/refine_run.h"

#include <ceres/types.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "backend/smoother/smoother_feed.h"
#include "core/ahrs.h"
#include "core/camera.h"
#include "core/error.h"
#include "core/rotation.h"
#include "core/time.h"
#include "tools/common/dataset_input.h"
#include "tools/refine/sensor_alignment.h"

namespace mimic::tools::refine {

namespace {

namespace fs = std::filesystem;
namespace smoother = backend::smoother;


using ObservationsByFrame = std::map<std::int64_t, std::vector<smoother::FeatureObservation>>;

// tracks.csv's matched rows, per frame (a row behind the camera has no pixel: left out).
ObservationsByFrame MatchedObservations(const std::vector<TrackObservation>& tracks,
                                        std::size_t frames, const std::string& tracks_file,
                                        int* count) {
  ObservationsByFrame out;
  *count = 0;
  for (const TrackObservation& t : tracks) {
    if (t.frame < 0 || t.frame >= static_cast<std::int64_t>(frames)) {
      core::ThrowFileError(tracks_file, "frame " + std::to_string(t.frame) +
                                            " is not a frame of trajectory.tum (" +
                                            std::to_string(frames) + " frames)");
    }
    if (t.status != TrackStatus::kMatched || !std::isfinite(t.u_px) || !std::isfinite(t.v_px)) {
      continue;
    }
    out[t.frame].push_back({static_cast<int>(t.feature_id), Eigen::Vector2d(t.u_px, t.v_px)});
    ++*count;
  }
  return out;
}

// pose_covariance.csv row k is frame k's (docs/run-folder.md); checked, not assumed.
void CheckPoseCovariance(const std::vector<PoseCovariance>& rows, const core::Trajectory& trajectory,
                         const std::string& file) {
  if (rows.size() != trajectory.size()) {
    core::ThrowFileError(file, std::to_string(rows.size()) + " rows, but trajectory.tum has " +
                                   std::to_string(trajectory.size()) + " frames");
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].t_ns != trajectory[k].t_ns) {
      core::ThrowFileError(file, "row " + std::to_string(k) + " has timestamp " +
                                     std::to_string(rows[k].t_ns) + " ns, frame " + std::to_string(k) +
                                     " of trajectory.tum " + std::to_string(trajectory[k].t_ns) + " ns");
    }
  }
}

// The map's points, each with its prior: sigma_m (RefineOptions::point_prior_sigma_m)
// isotropic, or the filter's final covariance where sigma_m is 0.
std::vector<smoother::PointEstimate> PointsOf(const std::vector<MapFeature>& map, double sigma_m) {
  std::vector<smoother::PointEstimate> points;
  for (const MapFeature& f : map) {
    smoother::PointEstimate p;
    p.id = static_cast<int>(f.id);
    p.p_W_m = f.p_W_m;
    p.P_p_W_m2 = sigma_m > 0.0 ? Eigen::Matrix3d(sigma_m * sigma_m * Eigen::Matrix3d::Identity())
                               : f.P_p_W_m2;
    p.known = f.known;
    points.push_back(p);
  }
  return points;
}

// The dataset's orientation and inertial samples handed to the feed in time order, up to each
// camera frame (a reading before a rate at the same time, so the rate carries it forward).
class SensorReplay {
 public:
  SensorReplay(const std::vector<core::OrientationSample>& orientation,
               const std::vector<core::InertialSample>& inertial)
      : orientation_(orientation), inertial_(inertial) {}

  void FeedUntil(core::Timestamp_ns t_ns, smoother::SmootherFeed* feed) {
    while (true) {
      const bool has_o = next_o_ < orientation_.size() && orientation_[next_o_].t_ns <= t_ns;
      const bool has_i = next_i_ < inertial_.size() && inertial_[next_i_].t_ns <= t_ns;
      if (!has_o && !has_i) return;
      if (has_o && (!has_i || orientation_[next_o_].t_ns <= inertial_[next_i_].t_ns)) {
        feed->AddOrientation(orientation_[next_o_++]);
      } else {
        feed->AddInertial(inertial_[next_i_++]);
      }
    }
  }

 private:
  const std::vector<core::OrientationSample>& orientation_;
  const std::vector<core::InertialSample>& inertial_;
  std::size_t next_o_ = 0;
  std::size_t next_i_ = 0;
};

RunFolder ReadInputRun(const std::string& run_dir) {
  RunFolder run = ReadRunFolder(run_dir);
  const RunFolderLayout layout(run_dir);
  if (run.trajectory.empty()) core::ThrowFileError(layout.Trajectory(), "has no pose");
  if (run.pose_covariance) CheckPoseCovariance(*run.pose_covariance, run.trajectory, layout.PoseCovariance());
  return run;
}

core::Dataset ReadInputDataset(const RefineFlags& flags, const AppConfig& config, bool need_orientation,
                               std::string* orientation_source) {
  core::Dataset dataset = LoadInputDataset(flags.dataset_dir, config);
  *orientation_source = dataset.has_orientation() ? "orient0" : "none";
  // As mimic_teleop does: where orient0 is missing, the AHRS on imu0 stands in.
  if (need_orientation && !dataset.has_orientation() && !dataset.inertial.empty()) {
    dataset.orientation = core::RunAhrs(dataset.inertial, config.ahrs);
    *orientation_source = "ahrs";
  }
  return dataset;
}

SolveOutcome OutcomeOf(const std::vector<ceres::Solver::Summary>& solves) {
  SolveOutcome o;
  o.solves = static_cast<int>(solves.size());
  o.usable = !solves.empty();
  for (const ceres::Solver::Summary& summary : solves) {
    o.iterations += summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
    o.solve_time_s += summary.total_time_in_seconds;
    o.usable = o.usable && summary.IsSolutionUsable();
  }
  if (solves.empty()) return o;
  o.initial_cost = solves.front().initial_cost;
  o.final_cost = solves.back().final_cost;
  o.termination = ceres::TerminationTypeToString(solves.back().termination_type);
  return o;
}

}  // namespace

void CheckInputFolders(const RefineFlags& flags) {
  if (!fs::is_directory(flags.run_dir)) core::ThrowFileError(flags.run_dir, "flag --run: no such run folder");
  if (!fs::is_directory(flags.dataset_dir)) {
    core::ThrowFileError(flags.dataset_dir, "flag --dataset: no such dataset folder");
  }
  const RunFolderLayout layout(flags.run_dir);
  if (!fs::exists(layout.Trajectory())) core::ThrowFileError(layout.Trajectory(), "missing (flag --run)");
  if (!fs::exists(layout.Tracks())) {
    core::ThrowFileError(layout.Tracks(), "missing: mimic_refine needs the matched features (flag --run)");
  }
  if (!flags.scenario_file.empty() && !fs::is_regular_file(flags.scenario_file)) {
    core::ThrowFileError(flags.scenario_file, "flag --scenario: no such file");
  }
}

std::vector<Eigen::Vector3d> FiniteDifferenceVelocities(const core::Trajectory& trajectory_WI) {
  const std::size_t n = trajectory_WI.size();
  std::vector<Eigen::Vector3d> v_W_mps(n, Eigen::Vector3d::Zero());
  if (n < 2) return v_W_mps;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1;
    const std::size_t b = k + 1 == n ? n - 1 : k + 1;
    const double dt_s = core::NanosecondsToSeconds(trajectory_WI[b].t_ns - trajectory_WI[a].t_ns);
    if (dt_s > 0.0) v_W_mps[k] = (trajectory_WI[b].p_RB - trajectory_WI[a].p_RB) / dt_s;
  }
  return v_W_mps;
}

RefineResult RefineRun(const RefineFlags& flags, const AppConfig& config,
                       ceres::IterationCallback* progress) {
  const backend::FilterOptions& filter = config.filter;
  const bool use_orientation = filter.sensors.use_orientation;
  const bool use_accelerometer = filter.sensors.use_accelerometer;
  const bool need_alignment = use_orientation || use_accelerometer;

  CheckInputFolders(flags);
  RefineResult result;
  const RunFolder run = ReadInputRun(flags.run_dir);
  const core::Dataset dataset =
      ReadInputDataset(flags, config, need_alignment, &result.orientation_source);
  const core::CameraCalibration calibration = config.camera ? *config.camera : dataset.camera;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(calibration);

  result.frames = static_cast<int>(run.trajectory.size());
  result.pose_covariance_from_run = run.pose_covariance.has_value();
  const ObservationsByFrame observations = MatchedObservations(
      run.tracks, run.trajectory.size(), RunFolderLayout(flags.run_dir).Tracks(),
      &result.matched_observations);
  const std::vector<smoother::PointEstimate> points = PointsOf(run.map, config.refine.point_prior_sigma_m);
  const std::vector<Eigen::Vector3d> v_W_mps = FiniteDifferenceVelocities(run.trajectory);

  // Aligned before the first frame (below), so no keyframe ever waits for R^WO.
  constexpr int kNoPendingKeyframes = 0;
  smoother::SmootherFeed feed(config.refine.keyframes, filter.q_IS, use_orientation, use_accelerometer,
                              filter.sensors.use_gyroscope, kNoPendingKeyframes);
  if (need_alignment) {
    const std::optional<SensorAlignment> alignment =
        MeanSensorAlignment(run.trajectory, dataset.orientation, filter.q_IS);
    if (!alignment) {
      core::ThrowFileError(flags.dataset_dir,
                           "no orientation reading within the run's time span (needed by " +
                               config.file + "'s orientation sensor or accelerometer)");
    }
    result.q_WO = smoother::AlignmentForSmoother(config.smoother, alignment->q_WO);
    result.alignment_readings = alignment->readings;
  }
  // Without either inertial sensor R^WO enters no residual; the feed still needs one to emit
  // keyframes.
  feed.SetAlignment(result.q_WO);

  smoother::SmootherGraph graph(config.smoother, *camera);
  SensorReplay replay(dataset.orientation, dataset.inertial);
  for (std::size_t k = 0; k < run.trajectory.size(); ++k) {
    const core::StampedPose& T_WI = run.trajectory[k];
    replay.FeedUntil(T_WI.t_ns, &feed);
    smoother::FeedFrame frame;
    frame.frame = static_cast<std::int64_t>(k);
    frame.t_ns = T_WI.t_ns;
    frame.filter.p_WI_m = T_WI.p_RB;
    frame.filter.q_WI = T_WI.q_RB;
    frame.filter.v_W_mps = v_W_mps[k];
    // The bias is not in the run folder; zero is the filter's own start value.
    frame.filter.b_W_mps2 = Eigen::Vector3d::Zero();
    if (run.pose_covariance) {
      frame.filter.P_p_W_m2 = (*run.pose_covariance)[k].P_p_W_m2;
      frame.filter.P_theta_W_rad2 = (*run.pose_covariance)[k].P_theta_W_rad2;
    }
    frame.points = points;
    const auto it = observations.find(frame.frame);
    if (it != observations.end()) frame.observations = it->second;
    for (const smoother::KeyframeInput& keyframe : feed.AddFrame(frame)) graph.AddKeyframe(keyframe);
  }
  result.keyframes = graph.num_keyframes();
  result.every_frame = result.keyframes == result.frames;
  result.residual_blocks = graph.num_residual_blocks();
  LOG(INFO) << "refine: " << result.keyframes << " keyframes of " << result.frames << " frames, "
            << result.matched_observations << " matched observations, " << result.residual_blocks
            << " residual blocks";

  const smoother::ResidualStatistics before = graph.Statistics();
  const CleaningOutcome cleaning = SolveAndClean(&graph, config.refine, progress);
  result.solve = OutcomeOf(cleaning.solves);
  result.solve.before = before;
  result.solve.after = graph.Statistics();
  result.solve.marginal_point_covariance = cleaning.marginal_covariance;
  result.solve.alignment_correction_rad = graph.alignment_rad();
  result.solve.focal_scale = graph.focal_scale();
  if (const std::optional<double> variance = graph.FocalScaleVariance()) {
    result.solve.focal_scale_sigma = std::sqrt(*variance);  // FocalScaleVariance: positive
  }

  // The refined folder: the run's own files, with the refined poses and points.
  result.refined = run;
  result.refined.trajectory.clear();
  for (const smoother::KeyframeEstimate& k : graph.Keyframes()) {
    core::StampedPose pose;
    pose.t_ns = k.t_ns;
    pose.p_RB = k.p_WI_m;
    pose.q_RB = k.q_WI;
    result.refined.trajectory.push_back(pose);
  }
  // The filter's covariances do not describe the refined poses; no NEES of them.
  result.refined.pose_covariance.reset();
  // summary.json is not read back (ReadRunFolder does not parse it): what was refined, how.
  result.refined.summary.text = {{"refined_by", "mimic_refine"},
                                 {"run", flags.run_dir},
                                 {"dataset", flags.dataset_dir},
                                 {"config", config.file},
                                 {"termination", result.solve.termination}};
  result.refined.summary.numbers = {{"frames", result.frames},
                                    {"keyframes", result.keyframes},
                                    {"iterations", result.solve.iterations},
                                    {"initial_cost", result.solve.initial_cost},
                                    {"final_cost", result.solve.final_cost}};
  // The refined map: the known features, and the points that passed every test, with the
  // batch's estimate and marginal covariance.
  const std::map<int, Eigen::Vector3d> refined_points = graph.Points();
  std::vector<MapFeature> refined_map;
  for (MapFeature f : run.map) {
    FeatureChange change;
    change.id = f.id;
    change.known = f.known;
    change.p_before_W_m = f.p_W_m;
    const int id = static_cast<int>(f.id);
    const auto kept = cleaning.kept.find(id);
    const auto removed = cleaning.removed.find(id);
    if (kept != cleaning.kept.end()) {
      change.refined = true;
      change.diagnostics = kept->second;
      f.p_W_m = refined_points.at(id);
      if (kept->second.covariance_W_m2) f.P_p_W_m2 = *kept->second.covariance_W_m2;
    } else if (removed != cleaning.removed.end()) {
      change.removed = removed->second.reason;
      change.removed_after_solve = removed->second.removed_after_solve;
      change.diagnostics = removed->second.diagnostics;
    } else if (!f.known) {
      change.removed = RemovalReason::kUnobserved;  // never in the problem
    }
    change.observations = change.diagnostics ? change.diagnostics->observations
                                             : graph.ObservationCount(id);
    change.p_after_W_m = f.p_W_m;
    if (!change.removed) refined_map.push_back(f);
    result.features.push_back(change);
  }
  result.refined.map = std::move(refined_map);
  return result;
}

}  // namespace mimic::tools::refine
