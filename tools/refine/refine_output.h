#pragma once
// mimic_refine's output folder: the refined run folder (docs/run-folder.md; mimic_eval reads
// it) and the report (refine_report.h), written into a staging folder beside OUT and renamed
// into place only when complete, so a failure leaves nothing half-written (and an earlier OUT
// stays until the new one replaces it).

#include <string>

#include "tools/eval/evaluation.h"
#include "tools/refine/refine_report.h"

namespace mimic::tools::refine {

// Throws core::Error naming --out when OUT exists and is neither an empty folder nor a run
// folder (holds trajectory.tum): mimic_refine replaces only what it could have written.
void CheckOutputFolder(const std::string& out_dir);

// mimic_eval's evaluation of `run_dir` on the flags' dataset (and scenario, when
// `with_scenario`). Throws core::Error naming the file or flag.
eval::EvalReport EvaluateRunFolder(const RefineFlags& flags, const std::string& run_dir,
                                   bool with_scenario);

// Writes report.result.refined and the report into flags.out_dir, evaluating the refined run
// (report->after) from the staged folder first. Throws core::Error naming the folder or file.
void WriteRefineOutput(RefineReport* report);

}  // namespace mimic::tools::refine
