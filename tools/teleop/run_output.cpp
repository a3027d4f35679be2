#include "tools/teleop/run_output.h"

#include <filesystem>

#include "core/error.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

void CheckOutputFolder(const std::string& dir) {
  const fs::path target(dir);
  if (!fs::exists(target)) return;
  const bool is_run = fs::exists(target / "trajectory.tum");
  if (!fs::is_directory(target) || (!is_run && !fs::is_empty(target))) {
    core::ThrowFileError(dir, "exists and is not a run folder; not replaced");
  }
}

void WriteRunFolderAtomically(const std::string& dir, const RunFolder& run) {
  const fs::path target(dir);
  CheckOutputFolder(dir);
  fs::path temp = target;
  temp += ".partial";
  fs::remove_all(temp);
  WriteRunFolder(temp.string(), run);
  fs::remove_all(target);
  fs::rename(temp, target);
}

}  // namespace mimic::tools::teleop
