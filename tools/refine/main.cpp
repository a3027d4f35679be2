// mimic_refine: a batch optimization over every keyframe of a recorded run, with the
// sliding-window smoother's residuals (backend/smoother), solved once with the sparse Schur
// solver; writes the refined run folder and a report of what changed. docs/refine.md.
//
//   mimic_refine --run RUN --dataset DIR --out OUT [--config FILE] [--scenario FILE]
//
// Exit status: 0 when OUT was written; 2 on bad input (a flag, file or value; nothing is
// written); 1 on an internal failure or a solve whose result Ceres marks unusable (OUT is
// then not written either).

#include <ceres/iteration_callback.h>
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <chrono>
#include <exception>
#include <iostream>
#include <string>

#include "core/error.h"
#include "tools/common/app_config.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"
#include "tools/refine/command_line.h"
#include "tools/refine/refine_output.h"
#include "tools/refine/refine_report.h"
#include "tools/refine/refine_run.h"

DEFINE_string(run, "", "the run folder to refine (docs/run-folder.md)");
DEFINE_string(dataset, "", "the dataset the run was made on");
DEFINE_string(out, "", "the refined run folder (with its report) to write");
DEFINE_string(config, mimic::tools::refine::kDefaultConfig,
              "the app config (filter:, smoother:, refine:, camera: sections)");
DEFINE_string(scenario, "",
              "a simulated dataset's scenario: adds the map accuracy against the scene");

namespace {

namespace refine = mimic::tools::refine;

refine::RefineFlags FlagsFromCommandLine() {
  refine::RefineFlags flags;
  flags.run_dir = FLAGS_run;
  flags.dataset_dir = FLAGS_dataset;
  flags.out_dir = FLAGS_out;
  flags.config_file = FLAGS_config;
  flags.scenario_file = FLAGS_scenario;
  return flags;
}

// The progress line: one log line per Ceres iteration (iteration, cost, time so far).
class ProgressLog : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    LOG(INFO) << "refine: iteration " << s.iteration << ", cost " << s.cost << " (change "
              << s.cost_change << "), " << s.cumulative_time_in_seconds << " s";
    return ceres::SOLVER_CONTINUE;
  }
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (const auto status = mimic::tools::ParseFlags(refine::Usage(), &argc, &argv)) return *status;
  const refine::RefineFlags flags = FlagsFromCommandLine();
  const std::string flag_error = refine::CheckRefineFlags(flags);
  if (!flag_error.empty()) {
    LOG(ERROR) << flag_error << "\n" << refine::Usage();
    return mimic::tools::kExitBadInput;
  }
  const auto start = std::chrono::steady_clock::now();
  try {
    refine::RefineReport report;
    report.flags = flags;
    // Everything that can fail on the input is checked before the solve.
    refine::CheckOutputFolder(report.flags.out_dir);
    const mimic::tools::AppConfig config = mimic::tools::LoadAppConfig(report.flags.config_file);
    report.cleaning = config.refine;
    refine::CheckInputFolders(report.flags);
    report.before = refine::EvaluateRunFolder(report.flags, report.flags.run_dir,
                                              !report.flags.scenario_file.empty());
    ProgressLog progress;
    report.result = refine::RefineRun(report.flags, config, &progress);
    report.refine_time_s = SecondsSince(start);
    if (!report.result.every_frame) {
      report.notes.push_back("keyframes only: trajectory.tum holds " +
                             std::to_string(report.result.keyframes) + " of the run's " +
                             std::to_string(report.result.frames) + " frames (refine.keyframes)");
    }
    report.notes.push_back(
        std::string(report.result.solve.marginal_point_covariance
                        ? "map.csv's covariances of the refined features are the batch's marginal ones"
                        : "the problem is rank-deficient: map.csv's covariances of the refined "
                          "features are each one's given the poses, smaller than the marginal ones") +
        "; pose_covariance.csv is left out, so mimic_eval computes no NEES");
    const refine::SolveOutcome& outcome = report.result.solve;
    if (!outcome.usable) {
      LOG(ERROR) << "the solve ended " << outcome.termination << " with an unusable result; "
                 << report.flags.out_dir << " not written";
      return mimic::tools::kExitFailure;
    }
    refine::WriteRefineOutput(&report);
    LOG(INFO) << "refine: " << outcome.iterations << " iterations, cost " << outcome.initial_cost
              << " -> " << outcome.final_cost << " (" << outcome.termination << "), " << report.refine_time_s
              << " s; written to " << report.flags.out_dir << " in " << SecondsSince(start) << " s";
    for (const auto* side : {&report.before, &report.after}) {
      const char* name = side == &report.before ? "filter" : "refined";
      if (side->trajectory) {
        LOG(INFO) << name << ": ATE rmse " << side->trajectory->ape.translation.rmse << " m";
      }
      if (side->map_accuracy) {
        LOG(INFO) << name << ": map rmse " << side->map_accuracy->error_m.rmse << " m over "
                  << side->map_accuracy->error_m.count << " features";
      }
    }
  } catch (const mimic::core::Error& e) {
    LOG(ERROR) << e.what();
    return mimic::tools::kExitBadInput;
  } catch (const std::exception& e) {
    LOG(ERROR) << "internal error: " << e.what();
    return mimic::tools::kExitFailure;
  }
  return mimic::tools::kExitOk;
}
