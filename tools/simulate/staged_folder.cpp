#include "tools/simulate/staged_folder.h"

#include <glog/logging.h>

#include <unistd.h>

#include <filesystem>

#include "core/error.h"

namespace mimic::tools::simulate {

namespace fs = std::filesystem;

namespace {
const char* const kStagingSuffix = ".part";
const char* const kDatasetMarkerFolder = "mav0";
}  // namespace

StagedFolder::StagedFolder(const std::string& final_path, bool replace_dataset)
    : final_path_(final_path) {
  fs::path final_fs(final_path);
  if (final_fs.filename().empty()) final_fs = final_fs.parent_path();  // "out/" -> "out"
  final_path_ = final_fs.string();
  // Unique per process, so two runs aimed at the same folder cannot clobber each other's work.
  staging_path_ = final_path_ + "." + std::to_string(::getpid()) + kStagingSuffix;
  std::error_code ec;
  if (fs::exists(final_fs, ec)) {
    const bool empty_folder = fs::is_directory(final_fs, ec) && fs::is_empty(final_fs, ec);
    const bool dataset = fs::is_directory(final_fs / kDatasetMarkerFolder, ec);
    if (!empty_folder && !(replace_dataset && dataset)) {
      core::ThrowFileError(final_path_, replace_dataset
                                            ? "exists and is not a dataset (no mav0/); not replacing it"
                                            : "exists and is not empty (pass --overwrite to replace a dataset)");
    }
    may_replace_ = true;
  }
  fs::create_directories(staging_path_, ec);
  if (ec) core::ThrowFileError(staging_path_, "cannot create folder: " + ec.message());
}

StagedFolder::~StagedFolder() {
  if (published_) return;
  std::error_code ec;
  fs::remove_all(staging_path_, ec);
  if (ec) LOG(WARNING) << staging_path_ << ": cannot remove the staging folder: " << ec.message();
}

void StagedFolder::Publish() {
  std::error_code ec;
  if (fs::exists(final_path_, ec)) {
    if (!may_replace_) core::ThrowFileError(final_path_, "appeared while simulating; not replacing it");
    fs::remove_all(final_path_, ec);  // an empty folder or a dataset, as the constructor checked
    if (ec) core::ThrowFileError(final_path_, "cannot remove the old dataset: " + ec.message());
  }
  fs::rename(staging_path_, final_path_, ec);
  if (ec) core::ThrowFileError(final_path_, "cannot move " + staging_path_ + " into place: " + ec.message());
  published_ = true;
}

}  // namespace mimic::tools::simulate
