#include "tools/refine/command_line.h"

#include <utility>
#include <vector>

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

namespace {

// "--name VALUE" or "--name=VALUE" at argv[*i]: true when it is this flag (the value taken,
// or *error naming the flag when it has none).
bool TakeValue(int argc, char** argv, int* i, const std::string& name, std::string* value,
               std::string* error) {
  const std::string arg = argv[*i];
  const std::string flag = "--" + name;
  if (arg == flag) {
    if (*i + 1 >= argc) {
      *error = flag + ": needs a value";
      return true;
    }
    *value = argv[++*i];
  } else if (arg.rfind(flag + "=", 0) == 0) {
    *value = arg.substr(flag.size() + 1);
  } else {
    return false;
  }
  if (value->empty() && error->empty()) *error = flag + ": needs a non-empty value";
  return true;
}

}  // namespace

CommandLine ParseCommandLine(int argc, char** argv) {
  CommandLine line;
  RefineFlags& o = line.flags;
  const std::vector<std::pair<const char*, std::string*>> flags = {
      {"run", &o.run_dir},         {"dataset", &o.dataset_dir},   {"out", &o.out_dir},
      {"config", &o.config_file},  {"scenario", &o.scenario_file}};
  for (int i = 1; i < argc && line.error.empty(); ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      line.help = true;
      return line;
    }
    bool known = false;
    for (const auto& [name, value] : flags) {
      if (TakeValue(argc, argv, &i, name, value, &line.error)) {
        known = true;
        break;
      }
    }
    if (!known) {
      line.error = arg.rfind("-", 0) == 0 ? "unknown flag " + arg + " (see --help)"
                                          : "unexpected argument '" + arg + "' (every input is a flag)";
    }
  }
  if (!line.error.empty()) return line;
  for (const auto& [name, value] : flags) {
    const std::string flag = name;
    if (flag != "scenario" && value->empty()) {
      line.error = "--" + flag + " is required (see --help)";
      return line;
    }
  }
  return line;
}

}  // namespace mimic::tools::refine
