#include "tools/teleop/replay.h"

#include <glog/logging.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>

#include "backend/estimator.h"
#include "core/ahrs.h"
#include "core/camera.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/sensor_stream.h"
#include "tools/common/app_config.h"
#include "tools/common/dataset_input.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The stages of timing.csv, in the order of backend::StageTimes.
const std::vector<std::string> kStageNames = {"predict", "select", "measure", "update", "map"};

bool TakeValue(int argc, char** argv, int* i, const std::string& arg, const std::string& name,
               std::string* value, std::string* error) {
  const std::string flag = "--" + name;
  if (arg == flag) {
    if (*i + 1 >= argc) {
      *error = flag + ": needs a value";
      return true;
    }
    *value = argv[++*i];
    return true;
  }
  if (arg.rfind(flag + "=", 0) == 0) {
    *value = arg.substr(flag.size() + 1);
    return true;
  }
  return false;
}

TrackStatus TrackStatusOf(const backend::FeatureReport& report) {
  switch (report.status) {
    case backend::FeatureTrackStatus::kMeasured: return TrackStatus::kMatched;
    case backend::FeatureTrackStatus::kFailed: return TrackStatus::kFailed;
    case backend::FeatureTrackStatus::kNotTried: return TrackStatus::kNotTried;
    case backend::FeatureTrackStatus::kInitializing:
      // A ray is always searched when predicted; its match feeds the depth particles.
      if (report.matched()) return TrackStatus::kMatched;
      return report.predicted_uv_px.allFinite() ? TrackStatus::kFailed : TrackStatus::kNotTried;
  }
  return TrackStatus::kNotTried;
}

void AppendFrame(int frame, const backend::FrameResult& r, double total_ms, RunFolder* run) {
  core::StampedPose pose;
  pose.t_ns = r.t_ns;
  pose.p_RB = r.p_WI_m;
  pose.q_RB = r.q_WI;
  run->trajectory.push_back(pose);

  PoseCovariance covariance;
  covariance.t_ns = r.t_ns;
  covariance.P_p_W_m2 = r.P_p_W_m2;
  covariance.P_theta_W_rad2 = r.P_theta_W_rad2;
  run->pose_covariance->push_back(covariance);

  FrameTiming timing;
  timing.frame = frame;
  timing.t_ns = r.t_ns;
  timing.features_in_map = r.features_in_map;
  timing.features_measured = r.features_measured;
  timing.stage_ms = {r.times.predict_ms, r.times.select_ms, r.times.measure_ms, r.times.update_ms,
                     r.times.map_ms};
  timing.total_ms = total_ms;
  run->timing.frames.push_back(timing);

  for (const backend::FeatureReport& f : r.features) {
    TrackObservation t;
    t.frame = frame;
    t.t_ns = r.t_ns;
    t.feature_id = f.id;
    const Eigen::Vector2d uv = f.matched() ? f.matched_uv_px : f.predicted_uv_px;
    t.u_px = uv.x();
    t.v_px = uv.y();
    t.status = TrackStatusOf(f);
    run->tracks.push_back(t);
  }
}

std::vector<MapFeature> MapOf(const backend::Estimator& estimator) {
  std::vector<MapFeature> map;
  for (const backend::MapPointReport& p : estimator.MapPoints()) {
    MapFeature f;
    f.id = p.id;
    f.p_W_m = p.p_W_m;
    f.P_p_W_m2 = 0.5 * (p.P_p_W_m2 + p.P_p_W_m2.transpose());
    f.known = p.known;
    f.first_frame = p.first_frame;
    f.promoted_frame = p.promoted_frame;
    f.p_W_at_promotion_m = p.p_W_at_promotion_m;
    f.tag = p.tag;
    map.push_back(f);
  }
  return map;
}

}  // namespace

const char* Usage() {
  return "mimic_teleop --dataset DIR --config configs/paper.yaml --out RUN [--no-inertial] "
         "[--no-vision]";
}

CommandLine ParseCommandLine(int argc, char** argv) {
  CommandLine cl;
  for (int i = 1; i < argc && cl.error.empty(); ++i) {
    const std::string arg = argv[i];
    if (TakeValue(argc, argv, &i, arg, "dataset", &cl.options.dataset_dir, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "config", &cl.options.config_file, &cl.error)) continue;
    if (TakeValue(argc, argv, &i, arg, "out", &cl.options.out_dir, &cl.error)) continue;
    if (arg == "--no-inertial") {
      cl.options.use_inertial = false;
    } else if (arg == "--no-vision") {
      cl.options.use_vision = false;
    } else if (arg == "--help" || arg == "-h") {
      cl.help = true;
    } else {
      cl.error = "unexpected argument '" + arg + "'";
    }
  }
  if (!cl.error.empty() || cl.help) return cl;
  if (cl.options.dataset_dir.empty()) cl.error = "--dataset: required (a dataset folder with mav0/, or a folder of images)";
  else if (cl.options.config_file.empty()) cl.error = "--config: required (e.g. configs/paper.yaml)";
  else if (cl.options.out_dir.empty()) cl.error = "--out: required (the run folder to write)";
  else if (!cl.options.use_inertial && !cl.options.use_vision) {
    cl.error = "--no-inertial and --no-vision together leave nothing to estimate with";
  }
  return cl;
}

RunFolder Replay(const ReplayOptions& options, ReplayOutcome* outcome) {
  AppConfig config = LoadAppConfig(options.config_file);
  core::Dataset dataset = LoadInputDataset(options.dataset_dir, config);
  const std::unique_ptr<core::CameraModel> camera =
      core::MakeCamera(config.camera ? *config.camera : dataset.camera);

  backend::FilterOptions filter = config.filter;
  filter.sensors.use_orientation = filter.sensors.use_orientation && options.use_inertial;
  filter.sensors.use_accelerometer = filter.sensors.use_accelerometer && options.use_inertial;
  filter.sensors.use_vision = filter.sensors.use_vision && options.use_vision;
  const bool need_orientation = filter.sensors.use_orientation || filter.sensors.use_accelerometer;
  std::string orientation_source = dataset.has_orientation() ? "orient0" : "none";
  if (need_orientation && !dataset.has_orientation()) {
    if (dataset.inertial.empty()) {
      core::ThrowFileError(options.dataset_dir, "no mav0/orient0 and no imu0 samples to run the AHRS on");
    }
    dataset.orientation = core::RunAhrs(dataset.inertial, config.ahrs);
    orientation_source = "ahrs";
    LOG(INFO) << "no orient0: AHRS on imu0 stands in (" << dataset.orientation.size() << " samples)";
  }

  core::SensorStreamOptions stream_options;
  stream_options.include_orientation = need_orientation;
  stream_options.include_inertial = filter.sensors.use_accelerometer;
  core::SensorStream stream = core::SensorStream::FromDataset(dataset, stream_options);

  backend::Estimator estimator(filter, config.frontend, *camera, filter.q_IS);
  RunFolder run;
  run.timing.stage_names = kStageNames;
  run.pose_covariance.emplace();
  ReplayOutcome result;
  const Clock::time_point start = Clock::now();
  core::SensorSample sample;
  while (stream.Next(&sample)) {
    const Clock::time_point sample_start = Clock::now();
    const std::optional<backend::FrameResult> frame = estimator.AddSample(sample);
    if (!frame) continue;
    const double total_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - sample_start).count();
    AppendFrame(result.frames, *frame, total_ms, &run);
    if (!frame->health.ok()) ++result.unhealthy_frames;
    ++result.frames;
    if (options.progress_every_frames > 0 && result.frames % options.progress_every_frames == 0) {
      LOG(INFO) << "frame " << result.frames << "/" << dataset.frames.size() << "  p_WI = ("
                << frame->p_WI_m.transpose() << ") m  map " << frame->features_in_map << " (+"
                << frame->features_initializing << " initializing)  measured "
                << frame->features_measured << "  " << total_ms << " ms";
    }
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  result.rejected_updates = estimator.rejected_updates();
  run.map = MapOf(estimator);

  run.summary.text = {{"dataset", options.dataset_dir},
                      {"config", options.config_file},
                      {"orientation_source", orientation_source},
                      {"use_vision", filter.sensors.use_vision ? "true" : "false"},
                      {"use_orientation", filter.sensors.use_orientation ? "true" : "false"},
                      {"use_accelerometer", filter.sensors.use_accelerometer ? "true" : "false"},
                      {"bootstrap", "assumed initial pose (filter.initial_p_WI_m, initial_q_WI_wxyz)"},
                      {"ended", "end_of_data"}};
  run.summary.numbers = {{"frames", static_cast<double>(result.frames)},
                         {"map_points", static_cast<double>(run.map.size())},
                         {"unhealthy_frames", static_cast<double>(result.unhealthy_frames)},
                         {"rejected_updates", static_cast<double>(result.rejected_updates)},
                         {"wall_s", result.wall_s}};
  if (outcome) *outcome = result;
  return run;
}

void CheckOutputFolder(const std::string& dir) {
  const fs::path target(dir);
  if (!fs::exists(target)) return;
  const bool is_run = fs::exists(target / "trajectory.tum");
  if (!fs::is_directory(target) || (!is_run && !fs::is_empty(target))) {
    core::ThrowFileError(dir, "exists and is not a run folder; not replaced");
  }
}

void WriteRunFolderAtomically(const std::string& dir, const RunFolder& run) {
  const fs::path target(dir);
  CheckOutputFolder(dir);
  fs::path temp = target;
  temp += ".partial";
  fs::remove_all(temp);
  WriteRunFolder(temp.string(), run);
  fs::remove_all(target);
  fs::rename(temp, target);
}

}  // namespace mimic::tools::teleop
