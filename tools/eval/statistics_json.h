#pragma once
// ErrorStatistics as a report.json object (count, rmse, mean, median, std, min, max), shared by
// mimic_eval's and mimic_refine's reports.

#include <string>

#include "tools/eval/json_writer.h"
#include "tools/eval/statistics.h"

namespace mimic::tools::eval {

void WriteStatistics(JsonWriter& json, const std::string& key, const ErrorStatistics& s);

}  // namespace mimic::tools::eval
