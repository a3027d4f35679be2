#include "tools/common/staged_output.h"
#include "tools/eval/report_files.h"

namespace mimic::tools::eval {

namespace {

const char* const kJsonFile = "report.json";
const char* const kMarkdownFile = "report.md";

}  // namespace

void WriteReport(const EvalReport& report, const std::string& out_dir) {
  StagedOutputFolder staging(out_dir, "report");
  const std::vector<std::string> plots = WritePlots(report, staging.path().string());
  WriteReportJson(report, (staging.path() / kJsonFile).string());
  WriteReportMarkdown(report, (staging.path() / kMarkdownFile).string(), plots);
  staging.Publish();
}

}  // namespace mimic::tools::eval
