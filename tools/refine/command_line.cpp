#include "tools/refine/command_line.h"

#include <utility>

namespace mimic::tools::refine {

const char* Usage() {
  return "mimic_refine --run RUN --dataset DIR --out OUT [--config FILE] [--scenario FILE]\n"
         "  refines a recorded run by a batch optimization over all its keyframes and writes\n"
         "  OUT: a run folder (mimic_eval reads it) with report.md, report.json and\n"
         "  feature_displacement.csv\n"
         "  --config defaults to configs/paper.yaml; --scenario (a simulated dataset's scenario)\n"
         "  adds the map's accuracy against the scene\n"
         "  exit status: 0 done; 1 internal failure; 2 bad input (nothing written)";
}

std::string CheckRefineFlags(const RefineFlags& flags) {
  for (const auto& [name, value] : {std::pair<const char*, const std::string*>{"run", &flags.run_dir},
                                    {"dataset", &flags.dataset_dir},
                                    {"out", &flags.out_dir},
                                    {"config", &flags.config_file}}) {
    if (value->empty()) return std::string("--") + name + " is required (see --help)";
  }
  return "";
}

}  // namespace mimic::tools::refine
