#include "tools/simulate/simulation.h"

#include <glog/logging.h>

#include <chrono>
#include <memory>

#include "core/camera.h"
#include "core/dataset_writer.h"
#include "tools/simulate/ground_truth.h"
#include "tools/simulate/inertial_sensor.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/orientation_sensor.h"
#include "tools/simulate/random.h"
#include "tools/simulate/renderer.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario_writer.h"
#include "tools/simulate/scene.h"
#include "tools/simulate/staged_folder.h"

namespace mimic::tools::simulate {

namespace {

// A progress line every this many frames.
constexpr int kProgressEveryFrames = 300;

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

SimulationSummary WriteSimulatedDataset(const Scenario& scenario, std::uint64_t seed,
                                        const std::string& dir) {
  const Clock::time_point start = Clock::now();
  SimulationSummary summary;
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(scenario.camera);
  const MotionModel motion(scenario.motion);
  const Scene scene(scenario.scene, seed);
  const Renderer renderer(scene, *camera, scenario.render);
  const PoseFunction pose_at = [&motion](double t_s) { return motion.PoseAt(t_s); };

  // The sensors as they physically are: the images come from scenario.camera, the inertial
  // samples from the mounted unit. The dataset records the nominal calibration, so injected
  // faults (scenario.faults) are errors a filter reading it does not know about.
  const InertialUnitOptions mounted_unit = MountedInertialUnit(scenario.inertial_unit, scenario.faults);

  core::DatasetWriter writer(dir);
  core::CameraCalibration camera_calibration = RecordedCameraCalibration(scenario.camera, scenario.faults);
  camera_calibration.exposure_s = scenario.render.exposure_s;
  camera_calibration.noise_sigma_grey = scenario.render.noise_sigma_grey;
  writer.SetCameraCalibration(camera_calibration);
  writer.SetInertialCalibration(InertialCalibrationOf(scenario.inertial_unit));
  writer.SetOrientationCalibration(OrientationCalibrationOf(scenario.inertial_unit));
  writer.SetMarkers(scenario.markers.map);

  const Clock::time_point render_start = Clock::now();
  const std::vector<core::Timestamp_ns> frame_times = SampleTimes_ns(scenario.camera.rate_hz, scenario.duration_s);
  for (size_t k = 0; k < frame_times.size(); ++k) {
    FrameRenderInfo info;
    const cv::Mat image = renderer.RenderFrame(pose_at, core::NanosecondsToSeconds(frame_times[k]),
                                               StreamSeed(seed, RandomStream::kImageNoise, k), &info);
    writer.AddCameraFrame(RecordedCameraStamp_ns(frame_times[k], scenario.faults), image);
    if (info.subframes > 1) ++summary.blurred_frames;
    summary.max_subframes = std::max(summary.max_subframes, info.subframes);
    summary.max_image_motion_px = std::max(summary.max_image_motion_px, info.image_motion_px);
    if ((k + 1) % kProgressEveryFrames == 0) {
      LOG(INFO) << "rendered " << (k + 1) << " / " << frame_times.size() << " frames";
    }
  }
  summary.frames = static_cast<int>(frame_times.size());
  summary.render_seconds = SecondsSince(render_start);

  Rng inertial_rng(StreamSeed(seed, RandomStream::kInertial, 0));
  const InertialSimulation inertial = SimulateInertialSensor(motion, mounted_unit, scenario.gravity_mps2,
                                                             scenario.duration_s, &inertial_rng);
  for (const core::InertialSample& s : inertial.samples) writer.AddInertial(s);
  summary.inertial_samples = static_cast<int>(inertial.samples.size());

  Rng orientation_rng(StreamSeed(seed, RandomStream::kOrientation, 0));
  const std::vector<core::OrientationSample> orientation =
      SimulateOrientationSensor(motion, mounted_unit, scenario.duration_s, &orientation_rng);
  for (const core::OrientationSample& s : orientation) writer.AddOrientation(s);
  summary.orientation_samples = static_cast<int>(orientation.size());

  const std::vector<core::EurocGroundTruthSample> truth =
      SimulateGroundTruth(motion, inertial.biases, scenario.ground_truth.rate_hz, scenario.duration_s);
  for (const core::EurocGroundTruthSample& g : truth) writer.AddGroundTruth(g);
  summary.ground_truth_samples = static_cast<int>(truth.size());

  for (const MarkerEventOptions& e : scenario.markers.events) {
    // A marker event is a camera frame's: it carries that frame's (recorded) stamp.
    writer.AddMarkerEvent(
        {RecordedCameraStamp_ns(SampleTime_ns(e.frame, scenario.camera.rate_hz), scenario.faults),
         e.marker_id});
  }
  writer.Finish();
  summary.total_seconds = SecondsSince(start);
  return summary;
}

SimulationSummary Simulate(const Scenario& scenario, std::uint64_t seed, const std::string& out_dir,
                           bool replace_dataset) {
  StagedFolder folder(out_dir, replace_dataset);
  const SimulationSummary summary = WriteSimulatedDataset(scenario, seed, folder.staging_path());
  folder.Publish();
  return summary;
}

SimulationSummary SimulateWithScenarioFile(Scenario scenario, std::uint64_t seed, const std::string& out_dir,
                                           bool replace_dataset, const std::string& header) {
  StagedFolder folder(out_dir, replace_dataset);
  scenario.seed = seed;
  const std::string staged_file = folder.staging_path() + "/" + kDatasetScenarioFile;
  WriteScenarioFile(scenario, header, staged_file);
  const Scenario written = LoadScenario(staged_file);
  const SimulationSummary summary = WriteSimulatedDataset(written, seed, folder.staging_path());
  folder.Publish();
  return summary;
}

}  // namespace mimic::tools::simulate
