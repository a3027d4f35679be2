#include <filesystem>
#include <unistd.h>

#include "core/error.h"
#include "tools/eval/report_files.h"

namespace mimic::tools::eval {

namespace {

namespace fs = std::filesystem;

const char* const kJsonFile = "report.json";
const char* const kMarkdownFile = "report.md";

// Removes the temporary folder unless the report made it into place.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(fs::path path) : path_(std::move(path)) {}
  ~TemporaryFolder() {
    if (!path_.empty()) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }
  void Release() { path_.clear(); }

 private:
  fs::path path_;
};

}  // namespace

void WriteReport(const EvalReport& report, const std::string& out_dir) {
  fs::path target = fs::absolute(fs::path(out_dir)).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "REPORT_DIR/"
  if (out_dir.empty() || target == target.root_path()) {
    core::ThrowFileError(out_dir, "is not a folder that a report can replace");
  }
  const fs::path parent = target.parent_path();
  const std::string suffix = "." + std::to_string(::getpid());
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) core::ThrowFileError(parent.string(), "cannot create the report's parent folder: " + ec.message());
  if (fs::exists(target, ec) && !fs::is_directory(target, ec)) {
    core::ThrowFileError(out_dir, "exists and is not a folder; not replaced");
  }

  // Beside the target (same file system), so the final rename is atomic.
  TemporaryFolder temp(parent / ("." + target.filename().string() + ".partial" + suffix));
  fs::remove_all(temp.path(), ec);
  fs::create_directory(temp.path(), ec);
  if (ec) core::ThrowFileError(temp.path().string(), "cannot create the temporary report folder: " + ec.message());

  const std::vector<std::string> plots = WritePlots(report, temp.path().string());
  WriteReportJson(report, (temp.path() / kJsonFile).string());
  WriteReportMarkdown(report, (temp.path() / kMarkdownFile).string(), plots);

  // An earlier report is moved aside first (a folder cannot be renamed over a non-empty one),
  // and removed once the new one is in place.
  TemporaryFolder old(parent / ("." + target.filename().string() + ".old" + suffix));
  if (fs::exists(target, ec)) {
    fs::rename(target, old.path(), ec);
    if (ec) core::ThrowFileError(out_dir, "cannot move the earlier report aside: " + ec.message());
  } else {
    old.Release();
  }
  fs::rename(temp.path(), target, ec);
  if (ec) {
    // Put the earlier report back; if even that fails, keep it where it is rather than lose it.
    std::error_code restore_ec;
    if (!old.path().empty()) fs::rename(old.path(), target, restore_ec);
    old.Release();
    core::ThrowFileError(out_dir, "cannot move the report into place: " + ec.message());
  }
  temp.Release();
}

}  // namespace mimic::tools::eval
