#pragma once
// What mimic_refine changed, as files of its output folder (docs/refine.md, "The report"):
// report.json (every figure), report.md (the tables) and feature_displacement.csv (per feature
// of the input map: before, after, how far it moved, and its error against the scene with
// --scenario). Before/after figures are mimic_eval's own (tools/eval/evaluation.h) on the
// input run and on the refined one.

#include <optional>
#include <string>
#include <vector>

#include "tools/eval/evaluation.h"
#include "tools/refine/command_line.h"
#include "tools/refine/refine_run.h"

namespace mimic::tools::refine {

inline constexpr char kReportJsonFile[] = "report.json";
inline constexpr char kReportMarkdownFile[] = "report.md";
inline constexpr char kDisplacementCsvFile[] = "feature_displacement.csv";

struct RefineReport {
  RefineFlags flags;
  RefineResult result;
  backend::smoother::RefineOptions cleaning;  // the thresholds the cleaning used (the config's)
  eval::EvalReport before;  // mimic_eval on the input run
  eval::EvalReport after;   // mimic_eval on the refined run
  double refine_time_s = 0.0;  // wall time of loading, replaying and solving
  std::vector<std::string> notes;
};

// Each writes through a temporary file renamed into place; throws core::Error naming the file.
void WriteDisplacementCsv(const RefineReport& report, const std::string& path);
void WriteReportJson(const RefineReport& report, const std::string& path);
void WriteReportMarkdown(const RefineReport& report, const std::string& path);

}  // namespace mimic::tools::refine
