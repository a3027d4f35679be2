#pragma once
// Short simulated datasets for the teleoperation tests, rendered by the simulator library
// (tools/simulate) into a test's temporary folder.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/dataset.h"
#include "tools/common/run_folder.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"

namespace mimic::test {

constexpr char kPaperRobotScenario[] = "configs/scenarios/paper_robot.yaml";

// paper_robot cut to its first `duration_s` seconds (motion 1: the user walks 2 m backward
// over 0-9 s, then looks right and down).
inline tools::simulate::Scenario ShortPaperRobot(double duration_s) {
  tools::simulate::Scenario s = tools::simulate::LoadScenario(kPaperRobotScenario);
  s.duration_s = duration_s;
  return s;
}

// paper_robot's room and sensors, the user walking `distance_m` straight toward the screen
// over `walk_s` seconds from the start and then standing until `duration_s`: the robot, which
// starts facing forward, drives without turning first.
inline tools::simulate::Scenario ForwardWalk(double distance_m, double walk_s, double duration_s) {
  tools::simulate::Scenario s = tools::simulate::LoadScenario(kPaperRobotScenario);
  s.duration_s = duration_s;
  tools::simulate::WaypointOptions start = s.motion.waypoints.front();
  tools::simulate::WaypointOptions end = start;
  end.t_s = walk_s;
  end.z_m = start.z_m + distance_m;
  tools::simulate::WaypointOptions last = end;
  last.t_s = duration_s;
  s.motion.waypoints = {start, end, last};
  return s;
}

// The ground-truth pose of I at t (the nearest sample at or after t; the last one past the end).
inline core::StampedPose GroundTruthPoseAt(const core::Dataset& dataset, core::Timestamp_ns t_ns) {
  const auto& gt = dataset.ground_truth;
  auto it = std::lower_bound(gt.begin(), gt.end(), t_ns,
                             [](const core::EurocGroundTruthSample& s, core::Timestamp_ns t) {
                               return s.pose.t_ns < t;
                             });
  if (it == gt.end()) --it;
  return it->pose;
}

// A run's summary.json number by key (a test failure, and -1, when it has none).
inline double SummaryNumber(const tools::RunFolder& run, const std::string& key) {
  for (const auto& [name, value] : run.summary.numbers) {
    if (name == key) return value;
  }
  ADD_FAILURE() << "summary has no " << key;
  return -1.0;
}

inline std::string SimulateInto(const tools::simulate::Scenario& scenario, const std::string& dir) {
  tools::simulate::Simulate(scenario, scenario.seed, dir);
  return dir;
}

// mimic_teleop's pipeline over `dataset_dir` with `config_file`, its run folder written to
// `run_dir` (no progress lines); returns run_dir.
inline std::string TeleopInto(const std::string& dataset_dir, const std::string& config_file,
                              const std::string& run_dir) {
  tools::teleop::TeleopOptions teleop;
  teleop.dataset_dir = dataset_dir;
  teleop.config_file = config_file;
  teleop.out_dir = run_dir;
  teleop.loop.progress_every_frames = 0;
  tools::teleop::TeleopOutcome outcome;
  tools::teleop::WriteRunFolderAtomically(run_dir,
                                          tools::teleop::RunTeleop(teleop, nullptr, {}, &outcome));
  return run_dir;
}

// A scenario cut to its first `duration_s` seconds and rendered at 1 ray per pixel (enough
// for the frontend, several times faster) into `dataset_dir`, then run through mimic_teleop's
// pipeline with `config_file` (no smoother, no progress lines).
struct ScenarioRun {
  tools::simulate::Scenario scenario;
  core::Dataset dataset;
  tools::RunFolder run;
};
inline ScenarioRun RunScenarioStart(const std::string& scenario_file, double duration_s,
                                    const std::string& config_file, const std::string& dataset_dir) {
  ScenarioRun r;
  r.scenario = tools::simulate::LoadScenario(scenario_file);
  r.scenario.duration_s = duration_s;
  r.scenario.render.samples_per_pixel = 1;
  SimulateInto(r.scenario, dataset_dir);
  tools::teleop::TeleopOptions teleop;
  teleop.dataset_dir = dataset_dir;
  teleop.config_file = config_file;
  teleop.loop.progress_every_frames = 0;
  tools::teleop::TeleopOutcome outcome;
  r.run = tools::teleop::RunTeleop(teleop, nullptr, {}, &outcome);
  r.dataset = core::LoadDataset(dataset_dir);
  return r;
}

}  // namespace mimic::test
