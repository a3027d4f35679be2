#include "tools/teleop/run_output.h"

#include <unistd.h>

#include <filesystem>

#include "core/error.h"

namespace mimic::tools::teleop {

namespace fs = std::filesystem;

namespace {

// Whether the run folder can be written where it goes: its staging folder (DIR.partial) is
// created in the nearest folder of DIR's path that exists, so a folder is made there and
// removed again now, before the first frame. A permission check alone would not do: root
// passes every one, and a read-only or virtual file system (/proc) refuses only the real thing.
void CheckWritable(const fs::path& target) {
  fs::path existing = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  while (!fs::exists(existing, ec) && existing.has_parent_path() &&
         existing.parent_path() != existing) {
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, ec)) {
    core::ThrowFileError(target.string(), existing.string() + " is not a folder; cannot write the run there");
  }
  const fs::path probe = existing / (".mimic_write_probe." + std::to_string(::getpid()));
  if (!fs::create_directory(probe, ec) || ec) {
    core::ThrowFileError(target.string(), "cannot write in " + existing.string() + ": " +
                                              (ec ? ec.message() : "the probe folder exists"));
  }
  fs::remove(probe, ec);
}

}  // namespace

void CheckOutputFolder(const std::string& dir) {
  const fs::path target(dir);
  if (!fs::exists(target)) {
    CheckWritable(target);
    return;
  }
  const bool is_run = fs::exists(target / "trajectory.tum");
  if (!fs::is_directory(target) || (!is_run && !fs::is_empty(target))) {
    core::ThrowFileError(dir, "exists and is not a run folder; not replaced");
  }
  CheckWritable(target);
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
