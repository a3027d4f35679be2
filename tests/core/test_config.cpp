// The typed config loader: values, defaults, and errors that name the file and the key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/camera_calibration.h"
#include "core/config.h"
#include "core/error.h"
#include "tests/test_data.h"
#include "tests/error_of.h"

namespace mimic::core {
namespace {

using test::ErrorOf;

using ::testing::HasSubstr;

std::string WriteYaml(const test::ScopedTempDir& dir, const std::string& name, const std::string& body) {
  const std::string path = dir.Join(name);
  std::ofstream(path) << "%YAML:1.0\n" << body;
  return path;
}

TEST(Config, ReadsTypedValuesAndDefaults) {
  test::ScopedTempDir dir("config_values");
  const std::string path = WriteYaml(dir, "a.yaml",
                                     "filter:\n  sigma: 2.5\n  count: 7\n  name: abc\n"
                                     "  flag: true\n  v: [1, 2.5, -3]\n");
  const ConfigFile file = ConfigFile::Open(path);
  const ConfigNode filter = file.Root().Section("filter");
  EXPECT_DOUBLE_EQ(filter.GetDouble("sigma", 0.0), 2.5);
  EXPECT_EQ(filter.GetInt("count", 0), 7);
  EXPECT_EQ(filter.GetString("name", ""), "abc");
  EXPECT_TRUE(filter.GetBool("flag", false));
  EXPECT_EQ(filter.GetVector("v", Eigen::Vector3d::Zero()), Eigen::Vector3d(1, 2.5, -3));
  EXPECT_DOUBLE_EQ(filter.GetDouble("absent", 4.25), 4.25);
  EXPECT_NO_THROW(file.CheckAllKeysUsed());
}

// ConfigFile::Keys: per key, the default its getter was given (typed as the getter) and the
// value the file holds; a required key has no default, an absent one no value, and a key only
// asked about (Has) and absent is listed as not read.
TEST(Config, KeysRecordTheDefaultsAndTheFilesValues) {
  test::ScopedTempDir dir("config_keys");
  const std::string path =
      WriteYaml(dir, "a.yaml", "s:\n  sigma: 2.5\n  count: 7\n  v: [1, 2]\n  name: abc\n");
  const ConfigFile file = ConfigFile::Open(path);
  const ConfigNode s = file.Root().Section("s");
  s.GetDouble("sigma", 1.5);
  s.GetInt("count", 3);
  s.GetVector("v", Eigen::Vector2d(0.5, 0.25));
  s.RequireString("name");
  s.GetBool("flag", true);
  EXPECT_FALSE(s.Has("section"));
  const std::map<std::string, ConfigKeyUse>& keys = file.Keys();
  ASSERT_EQ(keys.size(), 6u);
  EXPECT_EQ(keys.at("s.sigma").default_value, ConfigValue(1.5));
  EXPECT_EQ(keys.at("s.sigma").file_value, ConfigValue(2.5));
  EXPECT_EQ(keys.at("s.count").default_value, ConfigValue(3));
  EXPECT_EQ(keys.at("s.count").file_value, ConfigValue(7));
  EXPECT_EQ(keys.at("s.v").default_value, ConfigValue(std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(keys.at("s.v").file_value, ConfigValue(std::vector<double>{1.0, 2.0}));
  EXPECT_FALSE(keys.at("s.name").default_value);
  EXPECT_EQ(keys.at("s.name").file_value, ConfigValue(std::string("abc")));
  EXPECT_EQ(keys.at("s.flag").default_value, ConfigValue(true));
  EXPECT_FALSE(keys.at("s.flag").file_value);
  EXPECT_TRUE(keys.at("s.flag").read);
  EXPECT_FALSE(keys.at("s.section").read);
}

TEST(Config, TrailingCommentsAreNotPartOfStrings) {
  // cv::FileStorage, the parser before yaml-cpp, read `flag: true  # c` as "true  # c".
  test::ScopedTempDir dir("config_comments");
  const std::string path =
      WriteYaml(dir, "c.yaml", "flag: true    # on\nname: abc  # the name\nhash: a#b\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  EXPECT_TRUE(root.GetBool("flag", false));
  EXPECT_EQ(root.RequireString("name"), "abc");
  EXPECT_EQ(root.RequireString("hash"), "a#b");
}

TEST(Config, UnknownKeyIsNamed) {
  test::ScopedTempDir dir("config_unknown");
  const std::string path = WriteYaml(dir, "b.yaml", "filter:\n  sigma: 2.5\n  sigmma: 3.0\n");
  const ConfigFile file = ConfigFile::Open(path);
  file.Root().Section("filter").GetDouble("sigma", 0.0);
  const std::string message = ErrorOf([&] { file.CheckAllKeysUsed(); });
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("unknown key 'filter.sigmma'"));
}

TEST(Config, UnreadEmptyListIsUnknown) {
  test::ScopedTempDir dir("config_empty_list");
  const std::string path = WriteYaml(dir, "e.yaml", "objects: []\nobjets: []\n");
  const ConfigFile file = ConfigFile::Open(path);
  EXPECT_TRUE(file.Root().Sequence("objects").empty());
  EXPECT_THAT(ErrorOf([&] { file.CheckAllKeysUsed(); }), HasSubstr("unknown key 'objets'"));
}

TEST(Config, WrongTypeIsNamed) {
  test::ScopedTempDir dir("config_type");
  const std::string path = WriteYaml(dir, "c.yaml", "filter:\n  sigma: fast\n  n: 2.5\n");
  const ConfigNode filter = ConfigFile::Open(path).Root().Section("filter");
  std::string message = ErrorOf([&] { filter.GetDouble("sigma", 0.0); });
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("'filter.sigma'"));
  EXPECT_THAT(message, HasSubstr("expected a number"));
  message = ErrorOf([&] { filter.GetInt("n", 0); });
  EXPECT_THAT(message, HasSubstr("'filter.n'"));
  EXPECT_THAT(message, HasSubstr("expected an integer"));
}

TEST(Config, OutOfRangeIsNamed) {
  test::ScopedTempDir dir("config_range");
  const std::string path = WriteYaml(dir, "d.yaml", "sigma: -1.0\nv: [1, 2]\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  std::string message = ErrorOf([&] { root.GetDouble("sigma", 1.0, Range::Positive()); });
  EXPECT_THAT(message, HasSubstr("'sigma'"));
  EXPECT_THAT(message, HasSubstr("out of range"));
  message = ErrorOf([&] { root.GetVector("v", Eigen::Vector3d::Zero()); });
  EXPECT_THAT(message, HasSubstr("'v'"));
  EXPECT_THAT(message, HasSubstr("expected 3 numbers, got 2"));
}

TEST(Config, MissingAndMalformedFilesAreNamed) {
  test::ScopedTempDir dir("config_files");
  const std::string missing = dir.Join("missing.yaml");
  EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(missing); }), HasSubstr(missing));
  const std::string broken = WriteYaml(dir, "broken.yaml", "filter: [1, 2\n  x: {\n");
  const std::string message = ErrorOf([&] { ConfigFile::Open(broken); });
  EXPECT_THAT(message, HasSubstr(broken));
  EXPECT_THAT(message, HasSubstr("cannot parse"));
}

// Issue 23, hostile YAML: every problem is a core::Error naming the file (and the line), never
// another exception type, an abort or a hang.
TEST(HostileYaml, AnEmptyFlowKeyIsAnErrorNamingTheFile) {
  // cv::FileStorage threw std::length_error here, which the tools did not catch (abort).
  test::ScopedTempDir dir("yaml_empty_key");
  const std::string path = WriteYaml(dir, "k.yaml", "a: { : 1 }\n");
  const std::string message = ErrorOf([&] { ConfigFile::Open(path); });
  EXPECT_THAT(message, HasSubstr(path + ":2: cannot parse as YAML"));
}

TEST(HostileYaml, MalformedAndDeeplyNestedFlowCollectionsAreErrors) {
  test::ScopedTempDir dir("yaml_nested");
  const std::vector<std::string> bodies = {
      "a: [{b: [{c: [\n", "a: {[{a: [}]}\n", "a: [ {}, {[]}, [{}] ]\n", "{a: [b, {c: [d}]}]\n",
      "a: " + std::string(100000, '['), "a: " + std::string(50000, '{') + "\n"};
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string path = WriteYaml(dir, "n" + std::to_string(i) + ".yaml", bodies[i]);
    EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(path); }), HasSubstr(path)) << bodies[i].substr(0, 40);
  }
}

TEST(HostileYaml, DuplicateKeysAreAnErrorNamingTheLine) {
  test::ScopedTempDir dir("yaml_duplicate");
  const std::string path = WriteYaml(dir, "d.yaml", "filter:\n  sigma: 1.0\n  sigma: 2.0\n");
  const std::string message = ErrorOf([&] { ConfigFile::Open(path); });
  EXPECT_THAT(message, HasSubstr(path + ":4:"));
  EXPECT_THAT(message, HasSubstr("key 'sigma' appears twice"));
  // The same key in different maps is no duplicate.
  const std::string fine = WriteYaml(dir, "f.yaml", "a:\n  x: 1\nb:\n  x: 2\n");
  EXPECT_EQ(ConfigFile::Open(fine).Root().Section("b").GetInt("x", 0), 2);
}

TEST(HostileYaml, AnchorsAndAliasesAreRefused) {
  // A few lines of aliases expand into an exponential tree ("billion laughs").
  test::ScopedTempDir dir("yaml_alias");
  const std::string path =
      WriteYaml(dir, "a.yaml", "a: &x [1, 2]\nb: [*x, *x]\nc: [*b, *b]\n");
  EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(path); }), HasSubstr("not supported"));
}

// Integers are range-checked as written, not after a wrap into an int (4294967297 read as 1).
TEST(HostileYaml, IntegersBeyondAnIntAreOutOfRange) {
  test::ScopedTempDir dir("yaml_int");
  const std::string path = WriteYaml(
      dir, "i.yaml", "a: 4294967297\nb: -4294967297\nc: 2147483647\nd: 99999999999999999999999\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  std::string message = ErrorOf([&] { root.GetInt("a", 0, Range::Between(0, 10)); });
  EXPECT_THAT(message, HasSubstr("key 'a': value 4294967297 is out of range [0, 10]"));
  message = ErrorOf([&] { root.GetInt("b", 0); });
  EXPECT_THAT(message, HasSubstr("key 'b': value -4294967297 is out of range"));
  EXPECT_EQ(root.GetInt("c", 0), 2147483647);
  EXPECT_THAT(ErrorOf([&] { root.GetInt("d", 0); }), HasSubstr("key 'd'"));
  EXPECT_THAT(ErrorOf([&] { root.GetDouble("d", 0.0, Range::Between(0, 1)); }),
              HasSubstr("out of range"));
}

TEST(HostileYaml, NumbersThatOverflowADoubleAreNotFinite) {
  test::ScopedTempDir dir("yaml_huge");
  const std::string path = WriteYaml(dir, "h.yaml", "a: 1e400\nb: \"2.5\"\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  EXPECT_THAT(ErrorOf([&] { root.GetDouble("a", 0.0); }), HasSubstr("expected a finite number"));
  // A quoted number is a string.
  EXPECT_THAT(ErrorOf([&] { root.GetDouble("b", 0.0); }), HasSubstr("got a string"));
}

TEST(Config, RequiredKeysAndSections) {
  test::ScopedTempDir dir("config_required");
  const std::string path = WriteYaml(dir, "e.yaml", "a:\n  b: 1\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  EXPECT_THAT(ErrorOf([&] { root.Section("filter"); }), HasSubstr("'filter': missing section"));
  EXPECT_THAT(ErrorOf([&] { root.Section("a").RequireDouble("c"); }), HasSubstr("'a.c': missing"));
  EXPECT_THAT(ErrorOf([&] { root.Section("a").Section("b"); }), HasSubstr("expected a map"));
}

TEST(Config, MatricesInEurocAndFlatForm) {
  test::ScopedTempDir dir("config_matrix");
  const std::string path = WriteYaml(
      dir, "f.yaml",
      "T:\n  cols: 2\n  rows: 2\n  data: [1, 2, 3, 4]\nF: [5, 6, 7, 8]\nBad:\n  cols: 3\n  rows: 2\n"
      "  data: [1, 2, 3, 4, 5, 6]\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  Eigen::Matrix2d expected;
  expected << 1, 2, 3, 4;
  EXPECT_EQ(root.RequireMatrix("T", 2, 2), Eigen::MatrixXd(expected));
  expected << 5, 6, 7, 8;
  EXPECT_EQ(root.RequireMatrix("F", 2, 2), Eigen::MatrixXd(expected));
  EXPECT_THAT(ErrorOf([&] { root.RequireMatrix("Bad", 2, 2); }), HasSubstr("expected a 2x2 matrix"));
}

TEST(Config, SequencesOfMapsTrackTheirKeys) {
  test::ScopedTempDir dir("config_seq");
  const std::string path =
      WriteYaml(dir, "g.yaml", "items:\n  -\n    name: a\n  -\n    name: b\n    extra: 1\n");
  const ConfigFile file = ConfigFile::Open(path);
  const auto items = file.Root().Sequence("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].RequireString("name"), "a");
  EXPECT_EQ(items[1].RequireString("name"), "b");
  EXPECT_THAT(ErrorOf([&] { file.CheckAllKeysUsed(); }), HasSubstr("unknown key 'items[1].extra'"));
}

TEST(Config, StringChoicesAreChecked) {
  test::ScopedTempDir dir("config_choice");
  const std::string path = WriteYaml(dir, "h.yaml", "mode: sideways\n");
  const ConfigNode root = ConfigFile::Open(path).Root();
  const std::string message = ErrorOf([&] { root.GetString("mode", "none", {"se3", "sim3"}); });
  EXPECT_THAT(message, HasSubstr("'mode'"));
  EXPECT_THAT(message, HasSubstr("'sideways' is not one of 'se3', 'sim3'"));
}

// `base: FILE` (relative to the file's folder): the file's keys replace the base's, key by key
// inside sections, lists whole; keys only in the base are read from it; CheckAllKeysUsed covers
// both files.
TEST(ConfigBase, KeysReplaceTheBasesKeyByKey) {
  test::ScopedTempDir dir("config_base");
  WriteYaml(dir, "paper.yaml",
            "filter:\n  sigma: 2.5\n  count: 7\n  v: [1, 2, 3]\n  inner:\n    a: 1\n    b: 2\n"
            "robot:\n  speed: 0.3\n"
            "known:\n  - {x: 1.0}\n  - {x: 2.0}\n");
  const std::string path = WriteYaml(dir, "spec.yaml",
                                     "base: paper.yaml   # the paper's settings\n"
                                     "filter:\n  sigma: 0.5\n  v: [4, 5, 6]\n  inner:\n    b: 20\n"
                                     "known:\n  - {x: 9.0}\n");
  const ConfigFile file = ConfigFile::Open(path);
  const ConfigNode filter = file.Root().Section("filter");
  EXPECT_DOUBLE_EQ(filter.GetDouble("sigma", 0.0), 0.5);  // replaced
  EXPECT_EQ(filter.GetInt("count", 0), 7);                // from the base
  EXPECT_EQ(filter.GetVector("v", Eigen::Vector3d::Zero()), Eigen::Vector3d(4, 5, 6));
  const ConfigNode inner = filter.Section("inner");
  EXPECT_EQ(inner.GetInt("a", 0), 1);
  EXPECT_EQ(inner.GetInt("b", 0), 20);
  EXPECT_DOUBLE_EQ(file.Root().Section("robot").GetDouble("speed", 0.0), 0.3);  // only in the base
  const std::vector<ConfigNode> known = file.Root().Sequence("known");  // the list replaced whole
  ASSERT_EQ(known.size(), 1u);
  EXPECT_DOUBLE_EQ(known[0].RequireDouble("x"), 9.0);
  EXPECT_NO_THROW(file.CheckAllKeysUsed());
}

TEST(ConfigBase, ErrorsNameTheFileTheKeyCameFrom) {
  test::ScopedTempDir dir("config_base_errors");
  const std::string base = WriteYaml(dir, "base.yaml", "filter:\n  sigma: abc\n  typo_in_base: 1\n");
  const std::string top = WriteYaml(dir, "top.yaml", "base: base.yaml\nfilter:\n  count: x\n  typo: 2\n");
  {
    const ConfigFile file = ConfigFile::Open(top);
    const ConfigNode filter = file.Root().Section("filter");
    EXPECT_THAT(ErrorOf([&] { filter.GetDouble("sigma", 0.0); }),
                HasSubstr(base + ": key 'filter.sigma': expected a number"));
    EXPECT_THAT(ErrorOf([&] { filter.GetInt("count", 0); }),
                HasSubstr(top + ": key 'filter.count'"));
    EXPECT_THAT(ErrorOf([&] { filter.RequireDouble("absent"); }),
                HasSubstr(top + ": key 'filter.absent': missing"));
  }
  // Unknown keys: the opened file's first, then the base's.
  {
    const ConfigFile file = ConfigFile::Open(top);
    EXPECT_THAT(ErrorOf([&] { file.CheckAllKeysUsed(); }), HasSubstr(top + ": unknown key 'filter.count'"));
  }
  {
    const ConfigFile file = ConfigFile::Open(top);
    const ConfigNode filter = file.Root().Section("filter");
    ErrorOf([&] { filter.GetInt("count", 0); });
    ErrorOf([&] { filter.GetInt("typo", 0); });
    ErrorOf([&] { filter.GetDouble("sigma", 0.0); });
    EXPECT_THAT(ErrorOf([&] { file.CheckAllKeysUsed(); }),
                HasSubstr(base + ": unknown key 'filter.typo_in_base'"));
  }
}

TEST(ConfigBase, MissingBaseAndCyclesAreRefused) {
  test::ScopedTempDir dir("config_base_bad");
  const std::string top = WriteYaml(dir, "top.yaml", "base: nowhere.yaml\n");
  EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(top); }),
              HasSubstr(dir.Join("nowhere.yaml") + ": cannot open file (the base of " + top + ")"));
  const std::string a = WriteYaml(dir, "a.yaml", "base: b.yaml\nx: 1\n");
  WriteYaml(dir, "b.yaml", "base: a.yaml\ny: 2\n");
  EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(a); }), HasSubstr("a cycle"));
  const std::string self = WriteYaml(dir, "self.yaml", "base: self.yaml\n");
  EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(self); }), HasSubstr("a cycle"));
  const std::string number = WriteYaml(dir, "number.yaml", "base: 3\n");
  EXPECT_THAT(ErrorOf([&] { ConfigFile::Open(number); }),
              HasSubstr(number + ": key 'base': expected a file name"));
}

TEST(CameraCalibration, ReadsEurocSensorYaml) {
  MIMIC_REQUIRE_DATA();
  const std::string path = test::DataPath("euroc_v1_01_micro/mav0/cam0/sensor.yaml");
  const CameraCalibration calib = LoadCameraCalibration(ConfigFile::Open(path).Root());
  EXPECT_EQ(calib.width_px, 752);
  EXPECT_EQ(calib.height_px, 480);
  EXPECT_DOUBLE_EQ(calib.fu_px, 458.654);
  EXPECT_DOUBLE_EQ(calib.fv_px, 457.296);
  EXPECT_DOUBLE_EQ(calib.cu_px, 367.215);
  EXPECT_DOUBLE_EQ(calib.cv_px, 248.375);
  EXPECT_EQ(calib.distortion, DistortionModel::kRadialTangential);
  EXPECT_DOUBLE_EQ(calib.radtan[0], -0.28340811);
  EXPECT_DOUBLE_EQ(calib.radtan[3], 1.76187114e-05);
  EXPECT_DOUBLE_EQ(calib.T_BS(0, 3), -0.0216401454975);
  EXPECT_DOUBLE_EQ(calib.T_BS(1, 0), 0.999557249008);
  EXPECT_DOUBLE_EQ(calib.rate_hz, 20.0);
}

TEST(CameraCalibration, RejectsUnknownDistortionModel) {
  test::ScopedTempDir dir("calib_bad");
  const std::string path = WriteYaml(
      dir, "cam.yaml",
      "camera_model: pinhole\nresolution: [320, 240]\nintrinsics: [195, 195, 162, 125]\n"
      "distortion_model: fisheye\ndistortion_coefficients: [1, 2, 3, 4]\n");
  const std::string message =
      ErrorOf([&] { LoadCameraCalibration(ConfigFile::Open(path).Root()); });
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("'distortion_model'"));
}

// Issue 23: a resolution no camera has ended in std::bad_alloc (200000 px a side) or an int
// overflow (2e9); it is refused naming the file and the key.
TEST(CameraCalibration, RejectsAbsurdResolutions) {
  test::ScopedTempDir dir("calib_huge");
  for (const std::string side : {"200000", "2000000000", "0"}) {
    const std::string path = WriteYaml(
        dir, "cam" + side + ".yaml",
        "camera_model: pinhole\nresolution: [" + side + ", " + side +
            "]\nintrinsics: [195, 195, 162, 125]\ndistortion_model: none\n");
    const std::string message =
        ErrorOf([&] { LoadCameraCalibration(ConfigFile::Open(path).Root()); });
    EXPECT_THAT(message, HasSubstr(path + ": key 'resolution[0]': value " + side +
                                   " is out of range")) << side;
  }
}

}  // namespace
}  // namespace mimic::core
