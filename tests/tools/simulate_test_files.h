#pragma once
// Files for the simulator tests (test_simulate*.cpp): reading a file or a whole dataset folder
// back, and loading a scenario with one piece of its text replaced, to check the error.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/error.h"
#include "tests/test_data.h"
#include "tools/simulate/scenario.h"

namespace mimic::test {

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every regular file below `dir`, by its path relative to `dir`, with its bytes.
inline std::map<std::string, std::string> FilesUnder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = ReadAll(entry.path().string());
  }
  return files;
}

// The message of loading the scenario `base_path` with its first `from` replaced by `to`
// ("no error" when it loads). The message must name the file it was loaded from.
inline std::string ScenarioErrorWith(const std::string& base_path, const std::string& from, const std::string& to) {
  std::string text = ReadAll(base_path);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), to);
  ScopedTempDir temp("simulate_bad_scenario");
  const std::string path = temp.Join("bad.yaml");
  std::ofstream(path) << text;
  try {
    tools::simulate::LoadScenario(path);
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path));
    return e.what();
  }
  return "no error";
}

}  // namespace mimic::test
