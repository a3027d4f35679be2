#pragma once
// An output folder that appears complete or not at all: everything is written into a staging
// folder beside it ("<final>.<pid>.part"), renamed into place by Publish(). Without Publish() (an
// error, an exception) the staging folder is removed, so nothing half-written is left.

#include <string>

namespace mimic::tools::simulate {

class StagedFolder {
 public:
  // Throws core::Error naming `final_path` when it exists and is not an empty folder (unless
  // `replace_dataset` is set and it holds a dataset, i.e. has mav0/), or when the staging
  // folder cannot be created.
  StagedFolder(const std::string& final_path, bool replace_dataset);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  const std::string& staging_path() const { return staging_path_; }
  const std::string& final_path() const { return final_path_; }

  // Moves the staging folder to the final path (replacing what the constructor allowed).
  void Publish();

 private:
  std::string final_path_;
  std::string staging_path_;
  bool may_replace_ = false;  // the final path existed and the constructor accepted replacing it
  bool published_ = false;
};

}  // namespace mimic::tools::simulate
