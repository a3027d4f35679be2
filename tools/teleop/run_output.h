#pragma once
// Where a teleoperation run goes: the run folder (docs/run-folder.md), written atomically.

#include <string>

#include "tools/common/run_folder.h"

namespace mimic::tools::teleop {

// Writes `run` into a temporary sibling of `dir`, then renames it into place, so a reader
// never sees a half-written run. An existing `dir` is replaced only when it is a run folder
// (holds trajectory.tum) or empty; anything else is a core::Error.
void WriteRunFolderAtomically(const std::string& dir, const RunFolder& run);
// The same check on `dir` alone, before a run, so that a bad --out fails at once; also that a
// folder can be created where the run goes (an unwritable --out used to be found only after
// the whole run, a --realtime --robot session included).
void CheckOutputFolder(const std::string& dir);

}  // namespace mimic::tools::teleop
