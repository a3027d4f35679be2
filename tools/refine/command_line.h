#pragma once
// mimic_refine's options (docs/refine.md, "Usage"). The flags themselves are gflags, defined in
// tools/refine/main.cpp and translated once into RefineFlags; checked here for what the flags
// alone can tell; the run checks the files (tools/refine/refine_run.h).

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

// The first required flag that is missing or empty (--run, --dataset, --out, --config), as a
// message naming it; "" when all are there.
std::string CheckRefineFlags(const RefineFlags& flags);

// The synopsis --help prints.
const char* Usage();

}  // namespace mimic::tools::refine
