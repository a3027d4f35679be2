#pragma once
// An output folder that appears complete or not at all, replacing an earlier one: everything is
// written into a staging folder beside it (".NAME.partial.PID", same file system), and
// Publish() moves an earlier folder aside, renames the staging folder into place and removes
// the earlier one. Without Publish() (an error, an exception) the staging folder is removed.
// Used by mimic_eval (the report) and mimic_refine (the refined run and its report).

#include <filesystem>
#include <string>

namespace mimic::tools {

class StagedOutputFolder {
 public:
  // `what` names the output in messages ("report", "refined run"). Throws core::Error naming
  // `out_dir` when it is empty or a root, exists and is not a folder, or when the parent or the
  // staging folder cannot be created.
  StagedOutputFolder(const std::string& out_dir, const std::string& what);
  ~StagedOutputFolder();
  StagedOutputFolder(const StagedOutputFolder&) = delete;
  StagedOutputFolder& operator=(const StagedOutputFolder&) = delete;

  const std::filesystem::path& path() const { return staging_; }  // write here
  // Throws core::Error naming `out_dir` when a rename fails (the earlier folder is put back).
  void Publish();

 private:
  std::string out_dir_;
  std::string what_;
  std::filesystem::path target_;
  std::filesystem::path staging_;  // empty once published
};

}  // namespace mimic::tools
