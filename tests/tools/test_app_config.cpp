// configs/paper.yaml carries the paper's parameters, restates every default of the code exactly
// (one source of defaults: any difference fails), and the loader rejects what is wrong.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <opencv2/core/persistence.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/config.h"
#include "core/error.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/teleop/teleop_config.h"

namespace mimic::tools {
namespace {

using ::testing::HasSubstr;

constexpr char kPaperConfig[] = "configs/paper.yaml";  // tests run from the project root

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ErrorLoading(const std::string& path) {
  try {
    LoadAppConfig(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(PaperConfig, HoldsThePapersParameters) {
  const AppConfig config = LoadAppConfig(kPaperConfig);
  // Sec. IV.A: system and measurement noise.
  EXPECT_DOUBLE_EQ(config.filter.process.sigma_jerk_mps3, 6.0);
  EXPECT_DOUBLE_EQ(config.filter.process.sigma_angular_accel_radps2, 9.0);
  EXPECT_DOUBLE_EQ(config.filter.process.sigma_bias_rate_mps3, 1.0e-5);
  EXPECT_DOUBLE_EQ(config.filter.measurement.sigma_orientation, 3.0e-3);
  EXPECT_DOUBLE_EQ(config.filter.measurement.sigma_accel_mps2, 0.5);
  EXPECT_DOUBLE_EQ(config.filter.measurement.sigma_pixel_px, 1.0);
  // Sec. IV.A: the screen corners, with x^W to the user's left (docs/design.md).
  ASSERT_EQ(config.filter.known_features.size(), 4u);
  const double half_width_m = 1.22 / 2.0;
  const double half_height_m = 0.91 / 2.0;
  for (const auto& f : config.filter.known_features) {
    EXPECT_DOUBLE_EQ(std::abs(f.p_W_m.x()), half_width_m) << f.name;
    EXPECT_DOUBLE_EQ(std::abs(f.p_W_m.y()), half_height_m) << f.name;
    EXPECT_DOUBLE_EQ(f.p_W_m.z(), 2.0) << f.name;
  }
  // Sec. III: depth initialization.
  EXPECT_EQ(config.frontend.depth_init.num_particles, 100);
  EXPECT_DOUBLE_EQ(config.frontend.depth_init.min_depth_m, 0.5);
  EXPECT_DOUBLE_EQ(config.frontend.depth_init.max_depth_m, 5.0);
  EXPECT_EQ(config.frontend.detection.patch_size_px, 11);
  EXPECT_DOUBLE_EQ(config.frontend.matching.search_sigma, 3.0);
  // Sec. IV.C: robot policy (32 and 16 frames at 30 Hz).
  EXPECT_NEAR(config.robot.move_period_s, 32.0 / 30.0, 1e-6);
  EXPECT_NEAR(config.robot.head_period_s, 16.0 / 30.0, 1e-6);
  EXPECT_DOUBLE_EQ(config.robot.min_longitudinal_move_m, 0.2);
  EXPECT_DOUBLE_EQ(config.robot.min_lateral_move_m, 0.8);
  EXPECT_DOUBLE_EQ(config.robot.max_speed_mps, 0.3);
  EXPECT_EQ(config.robot.p_W_WE_m, Eigen::Vector3d(-1.5, -1.5, 0.0));
}

// ---- One source of defaults: the code's defaults are paper.yaml's values, key by key ------

// Keys the code reads without a default, by design: each known feature's name and position
// (a list paper.yaml gives in full; no default feature exists).
bool IsRequiredByDesign(const std::string& key) {
  static const std::regex kRequired(R"(filter\.known_features\[[0-9]+\]\.(name|p_W_m))");
  return std::regex_match(key, kRequired);
}
// Keys the code reads when present that paper.yaml leaves out, by design: `camera` (absent,
// the dataset's cam0/sensor.yaml is the calibration) and each known feature's `patch_file`
// (absent, its patch is cut from the first frame; paper.yaml's screen corners have none,
// configs/davison.yaml's features have one each).
bool IsOptionalByDesign(const std::string& key) {
  static const std::regex kPatchFile(R"(filter\.known_features\[[0-9]+\]\.patch_file)");
  return key == "camera" || std::regex_match(key, kPatchFile);
}

// The text of every scalar or flat list written in a config file, by dotted key path (list
// elements of maps, the known features, are left out: they have no defaults). Used for the
// precision a number is written with.
std::map<std::string, std::string> WrittenTexts(const std::string& path) {
  std::map<std::string, std::string> texts;
  std::ifstream in(path);
  static const std::regex kLine(R"(^( *)([A-Za-z0-9_]+):\s*(.*)$)");
  std::vector<std::pair<int, std::string>> sections;  // (indentation, name)
  int list_indent = -1;  // inside a list of maps below this indentation
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_match(line, m, kLine)) {
      const auto first = line.find_first_not_of(' ');
      if (first != std::string::npos && line[first] == '-' && list_indent < 0) {
        list_indent = static_cast<int>(first);
      }
      continue;
    }
    const int indent = static_cast<int>(m[1].length());
    if (list_indent >= 0 && indent > list_indent) continue;
    list_indent = -1;
    while (!sections.empty() && sections.back().first >= indent) sections.pop_back();
    std::string key;
    for (const auto& section : sections) key += section.second + ".";
    key += m[2].str();
    std::string value = m[3].str();
    const auto comment = value.find('#');
    if (comment != std::string::npos) value.erase(comment);
    value.erase(value.find_last_not_of(" \t") + 1);
    if (value.empty()) {
      sections.emplace_back(indent, m[2].str());
    } else {
      texts[key] = value;
    }
  }
  return texts;
}

// Significant digits of a number as written ("1.0666667": 8, "1.0e-5": 2, "100": 3).
int SignificantDigits(const std::string& text) {
  const std::string mantissa = text.substr(0, text.find_first_of("eE"));
  std::string digits;
  for (char c : mantissa) {
    if (std::isdigit(static_cast<unsigned char>(c))) digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  return first == std::string::npos ? 1 : static_cast<int>(digits.size() - first);
}

// A number written with at least this many significant digits is the rounding of a longer one
// (1.0666667 for 32/30 s): the code's default equals it to the written precision. Shorter
// texts are exact values and the default must equal them exactly.
constexpr int kRoundedTextDigits = 7;

bool NumbersAgree(double code, double paper, const std::string& text) {
  if (code == paper) return true;
  if (text.empty() || SignificantDigits(text) < kRoundedTextDigits) return false;
  // Half a unit in the last written digit.
  const double exponent = std::floor(std::log10(std::abs(paper)));
  const double half_unit = 0.5 * std::pow(10.0, exponent - (SignificantDigits(text) - 1));
  return std::abs(code - paper) <= half_unit;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::string inner = text;
  inner.erase(std::remove_if(inner.begin(), inner.end(),
                             [](char c) { return c == '[' || c == ']' || c == ' '; }),
              inner.end());
  std::stringstream s(inner);
  std::string item;
  while (std::getline(s, item, ',')) out.push_back(item);
  return out;
}

std::string Describe(const core::ConfigValue& value) {
  std::ostringstream out;
  out << std::setprecision(17);
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
          out << "[";
          for (size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
          out << "]";
        } else if constexpr (std::is_same_v<T, bool>) {
          out << (v ? "true" : "false");
        } else {
          out << v;
        }
      },
      value);
  return out.str();
}

// The code's default and paper.yaml's value are one value (the same getter type, equal).
bool ValuesAgree(const core::ConfigValue& code, const core::ConfigValue& paper,
                 const std::string& text) {
  if (code.index() != paper.index()) return false;
  if (const double* d = std::get_if<double>(&code)) {
    return NumbersAgree(*d, std::get<double>(paper), text);
  }
  if (const auto* v = std::get_if<std::vector<double>>(&code)) {
    const auto& p = std::get<std::vector<double>>(paper);
    const std::vector<std::string> texts = SplitList(text);
    if (v->size() != p.size()) return false;
    for (size_t i = 0; i < v->size(); ++i) {
      if (!NumbersAgree((*v)[i], p[i], i < texts.size() ? texts[i] : "")) return false;
    }
    return true;
  }
  return code == paper;
}

// Writes `node`'s maps (not its values) as empty sections: the loaders then run on every
// section paper.yaml has, with no key given, and hand back the code's defaults.
void WriteSkeleton(const cv::FileNode& node, int indent, std::ostream* out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const cv::FileNode child = *it;
    if (!child.isMap()) continue;
    bool has_maps = false;
    for (auto c = child.begin(); c != child.end(); ++c) has_maps = has_maps || (*c).isMap();
    *out << std::string(indent, ' ') << child.name() << ":" << (has_maps ? "\n" : " {}\n");
    if (has_maps) WriteSkeleton(child, indent + 2, out);
  }
}

// Every key a loader reads with a default is in paper.yaml with that default as its value, and
// every key paper.yaml holds is read with a default (or is required by design); a section the
// code reads and paper.yaml lacks is a difference too. So a key missing from a config file
// behaves as paper.yaml, and paper.yaml documents every default.
TEST(PaperConfig, EveryDefaultInCodeIsThePaperFilesValue) {
  test::ScopedTempDir dir("app_config_defaults");
  const std::string skeleton = dir.Join("skeleton.yaml");
  {
    cv::FileStorage paper(kPaperConfig, cv::FileStorage::READ);
    ASSERT_TRUE(paper.isOpened());
    std::ofstream out(skeleton);
    out << "%YAML:1.0\n";
    WriteSkeleton(paper.root(), 0, &out);
  }
  // Every tool's sections: the shared ones and mimic_teleop's own.
  TeleopLoopOptions loop;
  OperatorViewOptions view;
  WebOptions web;
  const core::ConfigFile code_file = core::ConfigFile::Open(skeleton);
  LoadAppConfig(code_file, teleop::TeleopSections(&loop, &view, &web));
  const core::ConfigFile paper_file = core::ConfigFile::Open(kPaperConfig);
  LoadAppConfig(paper_file, teleop::TeleopSections(&loop, &view, &web));
  const std::map<std::string, core::ConfigKeyUse>& code = code_file.Keys();
  const std::map<std::string, core::ConfigKeyUse>& paper = paper_file.Keys();
  const std::map<std::string, std::string> texts = WrittenTexts(kPaperConfig);

  int compared = 0;
  for (const auto& [key, use] : code) {
    if (!use.read) continue;  // asked about only (a section the skeleton has not)
    EXPECT_FALSE(use.file_value) << key << ": the skeleton holds no values";
    if (!use.default_value) {
      EXPECT_TRUE(IsRequiredByDesign(key)) << key << ": read without a default";
      continue;
    }
    const auto it = paper.find(key);
    if (it == paper.end() || !it->second.file_value) {
      ADD_FAILURE() << key << ": the code's default is " << Describe(*use.default_value)
                    << ", but paper.yaml does not have the key";
      continue;
    }
    const auto text = texts.find(key);
    const std::string written = text == texts.end() ? "" : text->second;
    EXPECT_TRUE(ValuesAgree(*use.default_value, *it->second.file_value, written))
        << key << ": the code's default is " << Describe(*use.default_value)
        << ", paper.yaml has " << Describe(*it->second.file_value) << " ('" << written << "')";
    ++compared;
  }
  for (const auto& [key, use] : paper) {
    if (!use.read) {
      EXPECT_TRUE(IsOptionalByDesign(key))
          << key << ": the code reads it when present, but paper.yaml does not have it";
      continue;
    }
    if (IsRequiredByDesign(key) || IsOptionalByDesign(key)) continue;
    const auto it = code.find(key);
    EXPECT_TRUE(it != code.end() && it->second.default_value)
        << key << ": in paper.yaml, but the code has no default for it";
  }
  // Every value paper.yaml writes was compared (its text was found for each key read).
  int written_values = 0;
  for (const auto& [key, text] : texts) written_values += code.count(key) ? 1 : 0;
  EXPECT_EQ(compared, written_values);
  EXPECT_GT(compared, 150);
}

TEST(PaperConfig, MisspeltKeyIsRejectedByName) {
  test::ScopedTempDir dir("app_config_typo");
  std::string text = ReadAll(kPaperConfig);
  const std::string key = "sigma_jerk_mps3:";
  text.replace(text.find(key), key.size(), "sigma_jerck_mps3:");
  const std::string path = dir.Join("typo.yaml");
  std::ofstream(path) << text;
  const std::string message = ErrorLoading(path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("filter.process_noise.sigma_jerck_mps3"));
}

TEST(PaperConfig, InconsistentValuesAreRejectedByName) {
  test::ScopedTempDir dir("app_config_range");
  std::string text = ReadAll(kPaperConfig);
  const std::string key = "max_depth_m: 5.0";
  text.replace(text.find(key), key.size(), "max_depth_m: 0.4");
  const std::string path = dir.Join("range.yaml");
  std::ofstream(path) << text;
  EXPECT_THAT(ErrorLoading(path), HasSubstr("frontend.depth_init.max_depth_m"));
}

// The calibration's focal-length σ is a relative error in [0, 1]; a negative one is refused.
TEST(PaperConfig, FocalScaleSigmaOutOfRangeIsRejectedByName) {
  test::ScopedTempDir dir("app_config_focal");
  std::string text = ReadAll(kPaperConfig);
  const std::string key = "sigma_focal_scale: 0.002";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "sigma_focal_scale: -0.01");
  const std::string path = dir.Join("focal.yaml");
  std::ofstream(path) << text;
  EXPECT_THAT(ErrorLoading(path), HasSubstr("smoother.sigma_focal_scale"));
}

// The time offset's prior: an offset beyond 0.5 s is a broken clock, and an estimate needs a
// positive prior std.
TEST(PaperConfig, TimeOffsetPriorOutOfRangeIsRejectedByName) {
  test::ScopedTempDir dir("app_config_time_offset");
  const std::pair<std::string, std::string> cases[] = {
      {"initial_s: 0.0", "initial_s: 0.6"},
      {"sigma_s: 0.05", "sigma_s: -0.01"},
      {"estimate: false                   # estimate t_d", "estimate: true\n    sigma_s_unused: 0"},
  };
  for (const auto& [key, replacement] : cases) {
    std::string text = ReadAll(kPaperConfig);
    ASSERT_NE(text.find(key), std::string::npos) << key;
    text.replace(text.find(key), key.size(), replacement);
    const std::string path = dir.Join("time_offset.yaml");
    std::ofstream(path) << text;
    EXPECT_THAT(ErrorLoading(path), HasSubstr("filter.time_offset.")) << replacement;
  }
  std::string text = ReadAll(kPaperConfig);
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"estimate: false", "estimate: true"},
                                 {"sigma_s: 0.05", "sigma_s: 0.0"}}) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
  }
  const std::string path = dir.Join("zero_sigma.yaml");
  std::ofstream(path) << text;
  EXPECT_THAT(ErrorLoading(path), HasSubstr("filter.time_offset.sigma_s"));
}

// mimic_refine's cleaning thresholds are positive: a zero sigma or residual bound (which
// would empty the map) is refused, naming the key.
TEST(PaperConfig, RefineCleaningBoundsMustBePositive) {
  test::ScopedTempDir dir("app_config_refine");
  for (const std::string key : {"max_point_sigma_m: 0.05", "max_reprojection_rms_sigma: 3.0"}) {
    std::string text = ReadAll(kPaperConfig);
    ASSERT_NE(text.find(key), std::string::npos) << key;
    const std::string name = key.substr(0, key.find(':'));
    text.replace(text.find(key), key.size(), name + ": 0.0");
    const std::string path = dir.Join(name + ".yaml");
    std::ofstream(path) << text;
    EXPECT_THAT(ErrorLoading(path), HasSubstr("refine." + name));
  }
}

// Issue 23: a standard deviation beyond any physical meaning passed a bare lower bound and then
// overflowed the initial covariance into a CHECK abort; it is refused by name.
TEST(PaperConfig, AnAbsurdSigmaIsRejectedByName) {
  test::ScopedTempDir dir("app_config_sigma");
  for (const std::string& key : {std::string("initial_sigma_position_m: 0.0"),
                                 std::string("sigma_jerk_mps3: 6.0")}) {
    std::string text = ReadAll(kPaperConfig);
    ASSERT_NE(text.find(key), std::string::npos) << key;
    const std::string name = key.substr(0, key.find(':'));
    text.replace(text.find(key), key.size(), name + ": 1.0e+200");
    const std::string path = dir.Join(name + ".yaml");
    std::ofstream(path) << text;
    const std::string message = ErrorLoading(path);
    EXPECT_THAT(message, HasSubstr(path));
    EXPECT_THAT(message, HasSubstr(name + "': value 1e+200 is out of range"));
  }
}

}  // namespace
}  // namespace mimic::tools
