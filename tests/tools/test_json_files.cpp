// mimic's JSON files (tools/common/json_file.h): summary.json and the reports read back with
// nlohmann-json as any reader would, with the values that were written.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "tests/test_data.h"
#include "tools/common/json_file.h"
#include "tools/common/run_folder.h"

namespace mimic::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(JsonFile, NumbersReadBackExactlyAndNonFiniteOnesAreNull) {
  test::ScopedTempDir dir("json_file_numbers");
  const std::string path = dir.Join("numbers.json");
  const double third = 1.0 / 3.0;
  WriteJsonFile(path, {{"integral", 1900.0},
                       {"negative", -7.0},
                       {"third", third},
                       {"tiny", 1e-300},
                       {"beyond_2^53", 18014398509481984.0 + 4.0},
                       {"nan", std::numeric_limits<double>::quiet_NaN()},
                       {"inf", -std::numeric_limits<double>::infinity()},
                       {"count", std::size_t{3}},
                       {"nested", {{"values", {0.5, std::numeric_limits<double>::quiet_NaN(), 2.0}}}}});
  const std::string text = ReadFile(path);
  // Integral doubles as integers, as the files always had them; two-space indent, one key a line.
  EXPECT_THAT(text, HasSubstr("{\n  \"integral\": 1900,\n  \"negative\": -7,\n"));
  EXPECT_EQ(text.back(), '\n');
  const Json read = Json::parse(text);
  EXPECT_TRUE(read["integral"].is_number_integer());
  EXPECT_EQ(read["integral"].get<double>(), 1900.0);
  EXPECT_EQ(read["third"].get<double>(), third);
  EXPECT_EQ(read["tiny"].get<double>(), 1e-300);
  EXPECT_TRUE(read["beyond_2^53"].is_number_float());  // not exact as an int: kept a double
  EXPECT_EQ(read["beyond_2^53"].get<double>(), 18014398509481988.0);
  EXPECT_TRUE(read["nan"].is_null());
  EXPECT_TRUE(read["inf"].is_null());
  EXPECT_EQ(read["count"].get<int>(), 3);
  EXPECT_EQ(read["nested"]["values"], Json::parse("[0.5, null, 2]"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(JsonFile, StringsAreEscapedAndInvalidUtf8Replaced) {
  test::ScopedTempDir dir("json_file_strings");
  const std::string path = dir.Join("strings.json");
  WriteJsonFile(path, {{"quoted", "a \"b\" \\ c\nd\te\x01"}, {"utf8", "\xc3\xa9"}, {"broken", "x\xff"}});
  const Json read = Json::parse(ReadFile(path));
  EXPECT_EQ(read["quoted"], "a \"b\" \\ c\nd\te\x01");
  EXPECT_EQ(read["utf8"], "\xc3\xa9");
  EXPECT_EQ(read["broken"], "x\xef\xbf\xbd");  // U+FFFD
}

TEST(JsonFile, AnUnwritablePathIsAnErrorNamingIt) {
  try {
    WriteJsonFile("/nonexistent/folder/x.json", Json::object());
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/folder/x.json"));
  }
}

TEST(SummaryJson, IsAFlatObjectOfTheTextThenTheNumbersInOrder) {
  test::ScopedTempDir dir("summary_json");
  const std::string path = dir.Join("summary.json");
  RunSummary summary;
  summary.text = {{"dataset", "data/faults \"clean\""}, {"ended", "end_of_data"}};
  summary.numbers = {{"frames", 1900.0},
                     {"frame_ms_mean", 3.25},
                     {"first_inconsistent_s", -1.0},
                     {"realtime_max_lateness_ms", std::numeric_limits<double>::quiet_NaN()}};
  WriteSummaryJson(path, summary);
  const std::string text = ReadFile(path);
  EXPECT_EQ(text,
            "{\n"
            "  \"dataset\": \"data/faults \\\"clean\\\"\",\n"
            "  \"ended\": \"end_of_data\",\n"
            "  \"frames\": 1900,\n"
            "  \"frame_ms_mean\": 3.25,\n"
            "  \"first_inconsistent_s\": -1,\n"
            "  \"realtime_max_lateness_ms\": null\n"
            "}\n");
  const Json read = Json::parse(text);
  EXPECT_EQ(read.size(), 6u);
  EXPECT_EQ(read.begin().key(), "dataset");
  EXPECT_EQ(read["dataset"], "data/faults \"clean\"");
  EXPECT_EQ(read["frame_ms_mean"].get<double>(), 3.25);
}

TEST(SummaryJson, AnEmptySummaryIsAnEmptyObject) {
  test::ScopedTempDir dir("summary_json_empty");
  const std::string path = dir.Join("summary.json");
  WriteSummaryJson(path, RunSummary{});
  EXPECT_EQ(Json::parse(ReadFile(path)), Json::object());
}

}  // namespace
}  // namespace mimic::tools
