// mimic_robot_path: the robot's path against the user's (the paper's Fig. 10), from
// mimic_robot_sim's state log and a mimic_teleop run folder (tools/robot_path/path_report.h,
// docs/teleop.md).
//   mimic_robot_path --state_csv FILE --run RUN [--dataset DIR] [--plot PNG]
// Prints the start and end of each path in WE, how far each ends from its start, the path
// lengths and how far the user's true path strays from the robot's. Exit status 0, or 2 on
// bad input (naming the flag or file).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "core/dataset.h"
#include "core/error.h"
#include "core/trajectory.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/robot_path/path_report.h"
#include "tools/robot_sim/state_log.h"

DEFINE_string(state_csv, "", "mimic_robot_sim's state log (--state_csv of mimic_robot_sim)");
DEFINE_string(run, "", "the mimic_teleop run folder (its trajectory.tum)");
DEFINE_string(dataset, "", "the run's dataset: adds the user's true path");
DEFINE_string(plot, "", "write a top-down plot of the paths to this PNG");

namespace {

using namespace mimic;
using tools::robot_path::Path2;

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
    Path2 robot;
    for (const tools::robot_sim::StateLogRow& row : tools::robot_sim::ReadStateLog(state_csv)) {
      robot.push_back(row.p_WE_m);
    }
    if (robot.empty()) core::ThrowFileError(state_csv, "no state rows");
    const Path2 estimate =
        tools::robot_path::UserPathInWE(core::ReadTumTrajectory(run_dir + "/trajectory.tum"));
    Path2 truth;
    if (!dataset_dir.empty()) {
      const core::Dataset dataset = core::LoadDataset(dataset_dir);
      truth = tools::robot_path::UserPathInWE(core::PosesOf(dataset.ground_truth));
    }
    std::printf("paths in WE (x forward, y left; the user's mapped by (x^WE, y^WE) = (z^W, x^W)):\n");
    Print("robot", tools::robot_path::Summarize(robot));
    if (!truth.empty()) Print("user (truth)", tools::robot_path::Summarize(truth));
    Print("user (estimate)", tools::robot_path::Summarize(estimate));
    if (!truth.empty()) {
      const auto d = tools::robot_path::DeviationOf(truth, robot);
      std::printf("user's true path to the robot's: mean %.3f m, max %.3f m\n", d.mean_m, d.max_m);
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
