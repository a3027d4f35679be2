#include "tools/common/staged_output.h"

#include <unistd.h>

#include "core/error.h"

namespace mimic::tools {

namespace fs = std::filesystem;

StagedOutputFolder::StagedOutputFolder(const std::string& out_dir, const std::string& what)
    : out_dir_(out_dir), what_(what) {
  target_ = fs::absolute(fs::path(out_dir)).lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();  // "OUT/"
  if (out_dir.empty() || target_ == target_.root_path()) {
    core::ThrowFileError(out_dir, "is not a folder that a " + what + " can replace");
  }
  const fs::path parent = target_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) core::ThrowFileError(parent.string(), "cannot create the " + what + "'s parent folder: " + ec.message());
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec)) {
    core::ThrowFileError(out_dir, "exists and is not a folder; not replaced");
  }
  const fs::path staging =
      parent / ("." + target_.filename().string() + ".partial." + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) core::ThrowFileError(staging.string(), "cannot create the temporary " + what + " folder: " + ec.message());
  staging_ = staging;
}

StagedOutputFolder::~StagedOutputFolder() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
}

void StagedOutputFolder::Publish() {
  // An earlier folder is moved aside first (a folder cannot be renamed over a non-empty one),
  // and removed once the new one is in place.
  const fs::path old = target_.parent_path() /
                       ("." + target_.filename().string() + ".old." + std::to_string(::getpid()));
  std::error_code ec;
  const bool had_earlier = fs::exists(target_, ec);
  if (had_earlier) {
    fs::remove_all(old, ec);
    fs::rename(target_, old, ec);
    if (ec) core::ThrowFileError(out_dir_, "cannot move the earlier " + what_ + " aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    // Put the earlier folder back; if even that fails, keep it where it is rather than lose it.
    std::error_code restore_ec;
    if (had_earlier) fs::rename(old, target_, restore_ec);
    core::ThrowFileError(out_dir_, "cannot move the " + what_ + " into place: " + ec.message());
  }
  staging_.clear();
  if (had_earlier) fs::remove_all(old, ec);
}

}  // namespace mimic::tools
