// mimic_robot_path: the robot's path against the user's (the paper's Fig. 10), from
// mimic_robot_sim's state log and a mimic_teleop run folder (tools/robot_path/path_report.h,
// docs/teleop.md).
//   mimic_robot_path --state_csv FILE --run RUN [--dataset DIR] [--plot PNG]
// Prints the start and end of each path in WE, how far each ends from its start, the path
// lengths and how far the user's true path strays from the robot's; for a --realtime run
// (its summary.json's realtime_steady_minus_sensor_ns) also the robot against the user at the
// same moment and the robot's lag (timed_comparison.h). Exit status 0, or 2 on bad input
// (naming the flag or file).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <iostream>
#include <string>

#include "core/dataset.h"
#include "core/error.h"
#include "core/trajectory.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/common/json_file.h"
#include "tools/robot_path/path_report.h"
#include "tools/robot_path/timed_comparison.h"
#include "tools/robot_sim/state_log.h"

DEFINE_string(state_csv, "", "mimic_robot_sim's state log (--state_csv of mimic_robot_sim)");
DEFINE_string(run, "", "the mimic_teleop run folder (its trajectory.tum)");
DEFINE_string(dataset, "", "the run's dataset: adds the user's true path");
DEFINE_string(plot, "", "write a top-down plot of the paths to this PNG");
DEFINE_double(max_lag_s, mimic::tools::robot_path::LagSearchOptions{}.max_lag_s,
              "the robot's lag behind the user is searched up to this [s] (a --realtime run)");
DEFINE_double(lag_step_s, mimic::tools::robot_path::LagSearchOptions{}.step_s,
              "... in steps of this [s]");

namespace {

using namespace mimic;
using tools::robot_path::Path2;
using tools::robot_path::TimedPath2;

// The run's realtime_steady_minus_sensor_ns, when its summary.json has it (a --realtime run).
std::optional<core::Timestamp_ns> SteadyMinusSensor(const std::string& run_dir) {
  const std::string path = run_dir + "/summary.json";
  if (!std::filesystem::exists(path)) return std::nullopt;
  const tools::Json summary = tools::ReadJsonFile(path);
  const auto it = summary.find("realtime_steady_minus_sensor_ns");
  if (it == summary.end()) return std::nullopt;
  if (!it->is_number()) core::ThrowFileError(path, "realtime_steady_minus_sensor_ns: not a number");
  return static_cast<core::Timestamp_ns>(it->get<double>());
}

const char* Usage() {
  return "mimic_robot_path --state_csv FILE --run RUN [--dataset DIR] [--plot PNG]";
}

void Print(const std::string& name, const tools::robot_path::PathSummary& s) {
  std::printf("%-17s start (%6.3f, %6.3f) m  end (%6.3f, %6.3f) m  end-start %.3f m  length %.2f m\n",
              name.c_str(), s.start_WE_m.x(), s.start_WE_m.y(), s.end_WE_m.x(), s.end_WE_m.y(),
              s.end_from_start_m, s.length_m);
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (const auto status = tools::ParseFlags(Usage(), &argc, &argv)) return *status;
  if (FLAGS_state_csv.empty() || FLAGS_run.empty()) {
    std::cerr << (FLAGS_state_csv.empty() ? "--state_csv" : "--run") << ": required\nusage: " << Usage()
              << "\n";
    return tools::kExitBadInput;
  }
  const std::string& state_csv = FLAGS_state_csv;
  const std::string& run_dir = FLAGS_run;
  const std::string& dataset_dir = FLAGS_dataset;
  const std::string& plot_png = FLAGS_plot;
  try {
    const tools::robot_path::LagSearchOptions lag_search{FLAGS_max_lag_s, FLAGS_lag_step_s};
    if (!(lag_search.step_s > 0.0) || !(lag_search.max_lag_s >= 0.0)) {
      std::cerr << "--lag_step_s must be positive and --max_lag_s not negative\n";
      return tools::kExitBadInput;
    }
    Path2 robot;
    TimedPath2 robot_timed;  // steady clock, until the offset is known
    for (const tools::robot_sim::StateLogRow& row : tools::robot_sim::ReadStateLog(state_csv)) {
      robot.push_back(row.p_WE_m);
      robot_timed.push_back({row.t_ns, row.p_WE_m});
    }
    if (robot.empty()) core::ThrowFileError(state_csv, "no state rows");
    const Path2 estimate =
        tools::robot_path::UserPathInWE(core::ReadTumTrajectory(run_dir + "/trajectory.tum"));
    Path2 truth;
    TimedPath2 truth_timed;
    if (!dataset_dir.empty()) {
      const core::Dataset dataset = core::LoadDataset(dataset_dir);
      const core::Trajectory poses = core::PosesOf(dataset.ground_truth);
      truth = tools::robot_path::UserPathInWE(poses);
      for (std::size_t i = 0; i < poses.size(); ++i) truth_timed.push_back({poses[i].t_ns, truth[i]});
    }
    std::printf("paths in WE (x forward, y left; the user's mapped by (x^WE, y^WE) = (z^W, x^W)):\n");
    Print("robot", tools::robot_path::Summarize(robot));
    if (!truth.empty()) Print("user (truth)", tools::robot_path::Summarize(truth));
    Print("user (estimate)", tools::robot_path::Summarize(estimate));
    if (!truth.empty()) {
      const auto d = tools::robot_path::DeviationOf(truth, robot);
      std::printf("user's true path to the robot's: mean %.3f m, max %.3f m\n", d.mean_m, d.max_m);
      if (const auto offset_ns = SteadyMinusSensor(run_dir)) {
        for (auto& p : robot_timed) p.t_ns -= *offset_ns;
        const auto c = tools::robot_path::CompareInTime(robot_timed, truth_timed, lag_search);
        std::printf("robot against the user at the same moment (%d positions): mean %.3f m, max %.3f m; "
                    "the robot lags the user by %.2f s (mean %.3f m at that lag)\n",
                    c.samples, c.mean_m, c.max_m, c.lag_s, c.mean_at_lag_m);
      }
    }
    if (!plot_png.empty()) {
      tools::robot_path::PlotPaths(robot, truth, estimate, plot_png);
      std::printf("plot: %s\n", plot_png.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return tools::kExitBadInput;
  }
  return tools::kExitOk;
}
