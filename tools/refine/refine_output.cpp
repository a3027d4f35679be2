#include "tools/refine/refine_output.h"

#include <filesystem>

#include "core/error.h"
#include "tools/common/staged_output.h"

namespace mimic::tools::refine {

namespace fs = std::filesystem;

void CheckOutputFolder(const std::string& out_dir) {
  const fs::path target(out_dir);
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  const bool is_run = fs::exists(target / "trajectory.tum", ec);
  if (!fs::is_directory(target, ec) || (!is_run && !fs::is_empty(target, ec))) {
    core::ThrowFileError(out_dir, "flag --out: exists and is not a run folder; not replaced");
  }
}

eval::EvalReport EvaluateRunFolder(const RefineFlags& flags, const std::string& run_dir,
                                   bool with_scenario) {
  eval::EvalOptions options;
  options.run_dir = run_dir;
  options.dataset_dir = flags.dataset_dir;
  if (with_scenario) options.scenario_file = flags.scenario_file;
  return eval::Evaluate(options);
}

void WriteRefineOutput(RefineReport* report) {
  const std::string& out_dir = report->flags.out_dir;
  CheckOutputFolder(out_dir);
  StagedOutputFolder staging(out_dir, "refined run");
  WriteRunFolder(staging.path().string(), report->result.refined);

  // With keyframes only, map.csv's first_frame no longer indexes trajectory.tum, which the
  // map accuracy needs to find each feature's detection pose.
  const bool map_by_frame = report->result.every_frame;
  if (!report->flags.scenario_file.empty() && !map_by_frame) {
    report->notes.push_back(
        "keyframes only: map.csv's frame numbers refer to the input run's frames, so the refined "
        "map's accuracy is not computed (configure refine.keyframes 0, 0, 0 for it)");
  }
  report->after = EvaluateRunFolder(report->flags, staging.path().string(), map_by_frame);
  WriteDisplacementCsv(*report, (staging.path() / kDisplacementCsvFile).string());
  WriteReportJson(*report, (staging.path() / kReportJsonFile).string());
  WriteReportMarkdown(*report, (staging.path() / kReportMarkdownFile).string());
  staging.Publish();
}

}  // namespace mimic::tools::refine
