#pragma once
// Where the tests find the recorded data of ../shared/data.
//
// One environment variable, MIMIC_DATA_DIR, names the folder; by default it is
// ../shared/data beside the project root. Where the folder is absent (a user's clone has no
// ../shared), data tests skip with a message saying so; under CI (CI=true) they fail instead,
// so a broken checkout cannot pass by skipping.

#include <gtest/gtest.h>

#include <string>

namespace mimic::test {

// The data folder, or "" when it does not exist.
std::string DataDir();

// The path of `relative` inside the data folder.
std::string DataPath(const std::string& relative);

// True under CI, where missing data is a failure.
bool RunningUnderCi();

// A fresh empty folder for one test's output, removed when the object goes out of scope.
class ScopedTempDir {
 public:
  explicit ScopedTempDir(const std::string& name);
  ~ScopedTempDir();
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;
  const std::string& path() const { return path_; }
  // path()/relative
  std::string Join(const std::string& relative) const;

 private:
  std::string path_;
};

}  // namespace mimic::test

// Skips (or under CI fails) the current test when the data folder is absent.
#define MIMIC_REQUIRE_DATA()                                                                  \
  do {                                                                                        \
    if (::mimic::test::DataDir().empty()) {                                                   \
      if (::mimic::test::RunningUnderCi()) {                                                  \
        FAIL() << "MIMIC_DATA_DIR (default ../shared/data) is missing, and CI=true requires it"; \
      }                                                                                       \
      GTEST_SKIP() << "no data folder: set MIMIC_DATA_DIR to ../shared/data to run this test"; \
    }                                                                                         \
  } while (0)
