#include "tools/simulate/simulation.h"

#include <glog/logging.h>

#include <chrono>

#include "core/dataset_writer.h"
#include "tools/simulate/ground_truth.h"
#include "tools/simulate/inertial_sensor.h"
#include "tools/simulate/motion.h"
#include "tools/simulate/occluder_truth.h"
#include "tools/simulate/orientation_sensor.h"
#include "tools/simulate/random.h"
#include "tools/simulate/sample_times.h"
#include "tools/simulate/scenario_writer.h"
#include "tools/simulate/scenario_camera.h"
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
  const ScenarioCamera camera(scenario, seed);
  const MotionModel& motion = camera.motion();
  const DropoutOptions& dropouts = scenario.faults.dropouts;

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
  const std::vector<core::Timestamp_ns>& frame_times = camera.frame_times_ns();
  for (size_t k = 0; k < frame_times.size(); ++k) {
    // A dropped frame is not rendered at all: every frame has its own noise stream, so the
    // others stay as they are.
    const FrameDrop drop = camera.DropOf(k);
    if (drop != FrameDrop::kKept) {
      ++(drop == FrameDrop::kGap ? summary.frames_dropped_in_gaps : summary.frames_dropped_at_random);
      continue;
    }
    FrameRenderInfo info;
    const cv::Mat image = camera.Render(k, &info);
    writer.AddCameraFrame(RecordedCameraStamp_ns(frame_times[k], scenario.faults), image);
    ++summary.frames;
    if (info.subframes > 1) ++summary.blurred_frames;
    summary.max_subframes = std::max(summary.max_subframes, info.subframes);
    summary.max_image_motion_px = std::max(summary.max_image_motion_px, info.image_motion_px);
    if ((k + 1) % kProgressEveryFrames == 0) {
      LOG(INFO) << "rendered " << (k + 1) << " / " << frame_times.size() << " frames";
    }
  }
  summary.render_seconds = SecondsSince(render_start);

  Rng inertial_rng(StreamSeed(seed, RandomStream::kInertial, 0));
  const InertialSimulation inertial = SimulateInertialSensor(motion, mounted_unit, scenario.gravity_mps2,
                                                             scenario.duration_s, &inertial_rng);
  // The streams are drawn whole and then thinned, so a gap changes no other sample.
  for (const core::InertialSample& s : inertial.samples) {
    if (InAnyGap(dropouts.imu_gaps, s.t_ns)) {
      ++summary.inertial_samples_dropped;
      continue;
    }
    writer.AddInertial(s);
    ++summary.inertial_samples;
  }

  Rng orientation_rng(StreamSeed(seed, RandomStream::kOrientation, 0));
  const std::vector<core::OrientationSample> orientation =
      SimulateOrientationSensor(motion, mounted_unit, scenario.duration_s, &orientation_rng);
  for (const core::OrientationSample& s : orientation) {
    if (InAnyGap(dropouts.orientation_gaps, s.t_ns)) {
      ++summary.orientation_samples_dropped;
      continue;
    }
    writer.AddOrientation(s);
    ++summary.orientation_samples;
  }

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
  // The occluder's pose is ground truth too, at its rate.
  if (camera.occluder() != nullptr) {
    const OccluderTruth truth =
        SampleOccluderTruth(camera.occluder()->path(), scenario.ground_truth.rate_hz, scenario.duration_s);
    WriteOccluderTruth(dir, truth);
    summary.occluder_samples = static_cast<int>(truth.samples.size());
  }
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
