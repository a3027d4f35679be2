#pragma once
// Dataset replay through the estimator (mimic_teleop's offline mode): load the config and
// the dataset, run backend::Estimator over the time-ordered sensor stream as fast as possible,
// and write the run folder (docs/run-folder.md, docs/teleop.md).

#include <functional>
#include <string>

#include "tools/common/run_folder.h"

namespace mimic::tools::teleop {

struct ReplayOptions {
  std::string dataset_dir;
  std::string config_file;
  std::string out_dir;
  bool use_inertial = true;  // false: orientation sensor and accelerometer off (vision only)
  bool use_vision = true;    // false: inertial only
  int progress_every_frames = 100;  // a progress line this often (0: none)
};

// What the tool parsed from its command line; `error` names the bad flag (empty when fine).
struct CommandLine {
  ReplayOptions options;
  bool help = false;
  std::string error;
};
CommandLine ParseCommandLine(int argc, char** argv);
const char* Usage();

struct ReplayOutcome {
  int frames = 0;
  int unhealthy_frames = 0;
  int rejected_updates = 0;
  double wall_s = 0.0;
};

// Runs the whole dataset and returns the run folder (not yet written). Throws core::Error
// naming the file on bad input (config, dataset, a missing orient0 and no inertial data).
RunFolder Replay(const ReplayOptions& options, ReplayOutcome* outcome);

// Writes `run` into a temporary sibling of `dir`, then renames it into place, so a reader
// never sees a half-written run. An existing `dir` is replaced only when it is a run folder
// (holds trajectory.tum) or empty; anything else is a core::Error.
void WriteRunFolderAtomically(const std::string& dir, const RunFolder& run);
// The same check on `dir` alone, before a run, so that a bad --out fails at once.
void CheckOutputFolder(const std::string& dir);

}  // namespace mimic::tools::teleop
