#pragma once
// ErrorStatistics as a report.json object (count, rmse, mean, median, std, min, max), shared by
// mimic_eval's and mimic_refine's reports.

#include "tools/common/json_file.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

Json StatisticsJson(const ErrorStatistics& s);

}  // namespace mimic::tools::eval
