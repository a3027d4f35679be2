#pragma once
// mimic_refine's command line (docs/refine.md, "Usage"). Checked here for what the flags alone
// can tell; the run checks the files (tools/refine/refine_run.h).

#include <string>

namespace mimic::tools::refine {

// The config used when --config is not given (run from the project root).
inline constexpr char kDefaultConfig[] = "configs/paper.yaml";

struct RefineFlags {
  std::string run_dir;        // --run: the run folder to refine (docs/run-folder.md)
  std::string dataset_dir;    // --dataset: the dataset it ran on
  std::string out_dir;        // --out: the refined run folder (with the report) to write
  std::string config_file = kDefaultConfig;  // --config: filter:, smoother:, refine: sections
  std::string scenario_file;  // --scenario: adds the map accuracy against the scene (optional)
};

// What the tool parsed; `error` names the bad flag (empty when fine).
struct CommandLine {
  RefineFlags flags;
  bool help = false;
  std::string error;
};

CommandLine ParseCommandLine(int argc, char** argv);
const char* Usage();

}  // namespace mimic::tools::refine
