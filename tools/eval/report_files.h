#pragma once
// The report's files: report.json (every figure), report.md (the tables) and the PNG plots,
// and writing them all into REPORT_DIR atomically.

#include <string>
#include <vector>

#include "tools/eval/evaluation.h"

namespace mimic::tools::eval {

void WriteReportJson(const EvalReport& report, const std::string& path);
void WriteReportMarkdown(const EvalReport& report, const std::string& path,
                         const std::vector<std::string>& plot_files);
// Writes the plots that apply to the report into `dir`; returns their file names.
std::vector<std::string> WritePlots(const EvalReport& report, const std::string& dir);

// Writes everything into a temporary folder beside `out_dir` and renames it into place at
// the end (replacing an earlier report), so a failure leaves no partial report behind.
// Throws core::Error naming the folder or file.
void WriteReport(const EvalReport& report, const std::string& out_dir);

}  // namespace mimic::tools::eval
