#include "tests/test_data.h"

#include <cstdlib>
#include <filesystem>

#include <unistd.h>

namespace mimic::test {

namespace fs = std::filesystem;

std::string DataDir() {
  const char* env = std::getenv("MIMIC_DATA_DIR");
  const fs::path dir = (env != nullptr && *env != '\0')
                           ? fs::path(env)
                           : fs::path(MIMIC_SOURCE_DIR) / ".." / "shared" / "data";
  std::error_code ec;
  return fs::is_directory(dir, ec) ? fs::canonical(dir, ec).string() : std::string();
}

std::string DataPath(const std::string& relative) { return (fs::path(DataDir()) / relative).string(); }

bool RunningUnderCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

ScopedTempDir::ScopedTempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("mimic_test_" + name + "_" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  path_ = dir.string();
}

ScopedTempDir::~ScopedTempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string ScopedTempDir::Join(const std::string& relative) const {
  return (fs::path(path_) / relative).string();
}

}  // namespace mimic::test
