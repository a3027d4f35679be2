// Every executable's command line (tools/common/flags.h): an unknown flag, a flag without its
// value, a value that does not parse and a non-finite number are refused with exit status 2
// and a message naming the flag (gflags alone would exit 1, and take "nan" for a double);
// --help lists the tool's own flags and exits 0. First the check itself on flags defined here,
// then each executable in build/bin/.

#include <gflags/gflags.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/child_process.h"
#include "tests/test_data.h"
#include "tools/common/exit_codes.h"
#include "tools/common/flags.h"

DEFINE_double(test_ratio, 0.5, "a double");
DEFINE_int32(test_count, 3, "an int32");
DEFINE_int64(test_seed, -1, "an int64");
DEFINE_uint32(test_size, 1, "a uint32");
DEFINE_string(test_name, "", "a string");
DEFINE_bool(test_switch, false, "a bool");
DEFINE_bool(no_test_thing, false, "a bool spelt --no-test-thing on the command line");

namespace mimic::tools {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kToolTimeout_s = 30.0;

// CheckFlags on "prog" + args.
std::string Check(std::vector<std::string> args) {
  args.insert(args.begin(), "prog");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return CheckFlags(static_cast<int>(argv.size()), argv.data());
}

TEST(CheckFlags, AcceptsWhatGflagsAcceptsAndSetsNothing) {
  EXPECT_EQ(Check({}), "");
  EXPECT_EQ(Check({"--test_ratio", "0.25", "--test_count=-4", "-test_seed", "12", "--test_name",
                   "-x", "--test_switch", "--test_size=7"}),
            "");
  EXPECT_EQ(Check({"--test_switch=false", "--notest_switch", "--no-test-thing", "--test-ratio=1e-3"}),
            "");
  EXPECT_EQ(Check({"--test_ratio", "1", "--", }), "");
  // Checked on a copy: the flags keep their values until gflags parses the command line.
  EXPECT_EQ(FLAGS_test_ratio, 0.5);
  EXPECT_EQ(FLAGS_test_count, 3);
  EXPECT_FALSE(FLAGS_test_switch);
  EXPECT_FALSE(FlagGiven("test_ratio"));
}

TEST(CheckFlags, RefusesUnknownFlagsAndPositionalArgumentsNamingThem) {
  EXPECT_EQ(Check({"--test_ratio=1", "--bogus", "2"}), "unknown flag --bogus (see --help)");
  EXPECT_EQ(Check({"-bogus=2"}), "unknown flag --bogus (see --help)");
  EXPECT_EQ(Check({"--notest_name"}), "unknown flag --notest_name (see --help)");  // not a bool
  EXPECT_EQ(Check({"stray"}), "unexpected argument 'stray' (every input is a flag)");
  EXPECT_EQ(Check({"--", "stray"}), "unexpected argument 'stray' (every input is a flag)");
  EXPECT_EQ(Check({"--test_switch", "true"}), "unexpected argument 'true' (every input is a flag)");
}

TEST(CheckFlags, RefusesMissingAndMalformedValuesNamingTheFlag) {
  EXPECT_EQ(Check({"--test_name"}), "flag --test_name is missing its value");
  EXPECT_EQ(Check({"--test_seed", "abc"}), "flag --test_seed: 'abc' is not a valid int64");
  EXPECT_EQ(Check({"--test_count=1.5"}), "flag --test_count: '1.5' is not a valid int32");
  EXPECT_EQ(Check({"--test_count=4294967296"}),
            "flag --test_count: '4294967296' is not a valid int32");
  EXPECT_EQ(Check({"--test_size=-1"}), "flag --test_size: '-1' is not a valid uint32");
  EXPECT_EQ(Check({"--test_seed="}), "flag --test_seed: '' is not a valid int64");
  EXPECT_EQ(Check({"--test_ratio", "x1"}), "flag --test_ratio: 'x1' is not a valid double");
  EXPECT_EQ(Check({"--test_ratio", "1e999"}), "flag --test_ratio: '1e999' is not a valid double");
  EXPECT_EQ(Check({"--test_switch=maybe"}), "flag --test_switch: 'maybe' is not a valid bool");
}

TEST(CheckFlags, RefusesNonFiniteNumbers) {
  for (const char* value : {"nan", "NaN", "inf", "-inf", "Infinity"}) {
    EXPECT_EQ(Check({"--test_ratio", value}),
              std::string("flag --test_ratio: '") + value + "' is not a finite number");
  }
}

TEST(CheckFlags, HelpIsFoundBeforeTheEndOfTheFlags) {
  auto help = [](std::vector<std::string> args) {
    args.insert(args.begin(), "prog");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    return HelpRequested(static_cast<int>(argv.size()), argv.data());
  };
  EXPECT_TRUE(help({"--help"}));
  EXPECT_TRUE(help({"--test_ratio", "1", "-h"}));
  EXPECT_TRUE(help({"-help"}));
  EXPECT_FALSE(help({"--test_name", "x"}));
  EXPECT_FALSE(help({"--", "--help"}));
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ToolRun {
  int status = -1;
  std::string out;  // stdout
  std::string log;  // stderr
};

// build/bin/mimic_<tool> with `args`, to its end.
ToolRun RunTool(const std::string& tool, const std::vector<std::string>& args) {
  test::ScopedTempDir dir("tool_flags_" + tool);
  const std::string log_file = dir.Join("stderr.log");
  ToolRun run;
  {
    test::ChildProcess child(test::BinaryPath("mimic_" + tool), args, log_file,
                             /*capture_stdout=*/true);
    EXPECT_TRUE(child.started()) << tool;
    char buffer[4096];
    while (true) {
      pollfd p{child.stdout_fd(), POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(kToolTimeout_s * 1000)) <= 0) break;
      const ssize_t n = ::read(child.stdout_fd(), buffer, sizeof(buffer));
      if (n <= 0) break;
      run.out.append(buffer, static_cast<std::size_t>(n));
    }
    run.status = child.Wait(kToolTimeout_s);
  }
  run.log = ReadFile(log_file);
  return run;
}

// Each executable with a flag of its own that --help must list.
const std::vector<std::pair<std::string, std::string>> kTools = {
    {"simulate", "-scenario"}, {"teleop", "-dataset"},     {"robot_sim", "-listen"},
    {"eval", "-estimate"},     {"refine", "-run"},         {"robot_path", "-state_csv"},
    {"imu_send", "-udp"},      {"montecarlo", "-runs"}};

TEST(ToolFlags, EveryToolRefusesAnUnknownFlagWithStatusTwoNamingIt) {
  for (const auto& [tool, flag] : kTools) {
    const ToolRun run = RunTool(tool, {"--bogus_flag", "1"});
    EXPECT_EQ(run.status, kExitBadInput) << tool << ": " << run.log;
    EXPECT_THAT(run.log, HasSubstr("unknown flag --bogus_flag")) << tool;
  }
}

// The same shared check as above (CheckFlags); two tools show that their mains run it.
TEST(ToolFlags, ToolsRefuseAPositionalArgumentWithStatusTwo) {
  for (const std::string tool : {"teleop", "robot_path"}) {
    const ToolRun run = RunTool(tool, {"stray"});
    EXPECT_EQ(run.status, kExitBadInput) << tool << ": " << run.log;
    EXPECT_THAT(run.log, HasSubstr("unexpected argument 'stray'")) << tool;
  }
}

TEST(ToolFlags, EveryToolListsItsOwnFlagsWithHelpAndExitsZero) {
  for (const auto& [tool, flag] : kTools) {
    const ToolRun run = RunTool(tool, {"--help"});
    EXPECT_EQ(run.status, kExitOk) << tool << ": " << run.log;
    EXPECT_THAT(run.out, HasSubstr("mimic_")) << tool;  // the usage line
    EXPECT_THAT(run.out, HasSubstr(flag + " (")) << tool;
    EXPECT_THAT(run.out, Not(HasSubstr("-logtostderr"))) << tool;  // glog's flags are not its own
  }
}

TEST(ToolFlags, MalformedAndNonFiniteValuesExitTwoNamingTheFlag) {
  struct Case {
    std::string tool;
    std::vector<std::string> args;
    std::string message;
  };
  const Case cases[] = {
      {"simulate", {"--seed", "abc"}, "flag --seed: 'abc' is not a valid int64"},
      {"robot_sim", {"--duration_s", "nan"}, "flag --duration_s: 'nan' is not a finite number"},
      {"imu_send", {"--speed=inf"}, "flag --speed: 'inf' is not a finite number"},
      {"eval", {"--timing_bin_features", "five"}, "flag --timing_bin_features: 'five'"},
      {"refine", {"--run"}, "flag --run is missing its value"},
      {"robot_path", {"--plot"}, "flag --plot is missing its value"},
      {"teleop", {"--progress_every", "x"}, "flag --progress_every: 'x' is not a valid int32"},
  };
  for (const Case& c : cases) {
    const ToolRun run = RunTool(c.tool, c.args);
    EXPECT_EQ(run.status, kExitBadInput) << c.tool << " " << c.args[0] << ": " << run.log;
    EXPECT_THAT(run.log, HasSubstr(c.message)) << c.tool;
  }
}

// The flags reach TeleopOptions: each refusal below is CheckTeleopOptions' or the translation's,
// so the flag must have been read (CheckTeleopOptions itself is tested on TeleopOptions in
// test_teleop_loop.cpp and test_teleop_live.cpp; the value checks above, on CheckFlags).
TEST(ToolFlags, TeleopTranslatesItsFlagsIntoItsOptions) {
  const std::vector<std::string> base = {"--config", "configs/paper.yaml", "--out", "/nonexistent/run"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunTool("teleop", args);
  };
  struct Case {
    std::vector<std::string> extra;
    std::string message;
  };
  const Case cases[] = {
      {{"--dataset", "d", "--no-inertial", "--no-vision"}, "--no-inertial and --no-vision"},
      {{"--camera", "0", "--live_timestamps", "gps"}, "--live_timestamps"},
      // The default value, given explicitly with --dataset, is still refused.
      {{"--dataset", "d", "--live_timestamps", "arrival"}, "--live_timestamps: only with"},
      {{"--dataset", "d", "--imu_latency_s", "0"}, "--imu_latency_s: only with"},
      {{"--dataset", "d", "--progress_every", "-1"}, "--progress_every: -1"},
      {{"--dataset", "d", "--robot", "tcp://127.0.0.1:0"}, "--robot tcp://127.0.0.1:0"},
      {{"--dataset", "d", "--headless"}, "--headless: needs --view_out"},
      {{"--dataset", "d", "--camera_yaml", "f"}, "--camera_yaml: only with --camera"},
      {{"--camera", "0", "--realtime"}, "--realtime: only with --dataset"},
  };
  for (const Case& c : cases) {
    const ToolRun run = with(c.extra);
    EXPECT_EQ(run.status, kExitBadInput) << c.extra[0] << ": " << run.log;
    EXPECT_THAT(run.log, HasSubstr(c.message)) << c.extra[0] << " " << c.extra.back();
  }
  const ToolRun no_config = RunTool("teleop", {"--dataset", "d", "--out", "o"});
  EXPECT_EQ(no_config.status, kExitBadInput);
  EXPECT_THAT(no_config.log, HasSubstr("--config: required"));
}

}  // namespace
}  // namespace mimic::tools
