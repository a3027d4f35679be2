#pragma once
// The Monte-Carlo table (docs/montecarlo.md): one row per run and stage, then per config and
// stage the median and the worst case over the set, as markdown and as CSV.

#include <string>
#include <vector>

#include "tools/montecarlo/run_figures.h"

namespace mimic::tools::montecarlo {

// The markdown text (headed by `title` lines) and the CSV text of `runs`; `outlier_m` names
// the features_over column.
std::string MarkdownTable(const std::vector<RunFigures>& runs, double outlier_m, const std::string& title);
std::string CsvTable(const std::vector<RunFigures>& runs, double outlier_m);

}  // namespace mimic::tools::montecarlo
