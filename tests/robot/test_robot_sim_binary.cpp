// The mimic_robot_sim executable itself (build/bin/, beside this test's folder): it prints its
// port, answers malformed commands with nacks and stays up, exits cleanly on SIGTERM, exits 2 on
// bad input; killed mid-run, the link keeps accepting commands and reconnects when it returns.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/text_table.h"
#include "robot/clock.h"
#include "robot/line_splitter.h"
#include "robot/policy_options.h"
#include "robot/socket.h"
#include "robot/tcp_robot_link.h"
#include "tests/test_data.h"
#include "tests/child_process.h"
#include "tests/robot/wait_helpers.h"

extern char** environ;

namespace mimic::robot {
namespace {

using test::kMaxWait_s;
using test::SecondsSince;
using test::VoluntaryContextSwitches;
using test::WaitFor;

namespace fs = std::filesystem;
using ::testing::HasSubstr;


std::string SimulatorPath() { return test::BinaryPath("mimic_robot_sim"); }

// One run of the simulator, its stdout on a pipe, its log in a file.
class SimProcess {
 public:
  SimProcess(const std::vector<std::string>& args, const std::string& log_path)
      : child_(SimulatorPath(), args, log_path, /*capture_stdout=*/true) {}

  // The port from "mimic_robot_sim listening on HOST:PORT", or -1.
  int Port() {
    std::string text;
    const core::Timestamp_ns start_ns = SteadyNow_ns();
    while (SecondsSince(start_ns) < kMaxWait_s) {
      pollfd p{child_.stdout_fd(), POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char c;
      if (::read(child_.stdout_fd(), &c, 1) != 1) return -1;
      if (c != '\n') {
        text.push_back(c);
        continue;
      }
      const auto colon = text.rfind(':');
      if (text.find("listening on") == std::string::npos || colon == std::string::npos) return -1;
      return std::stoi(text.substr(colon + 1));
    }
    return -1;
  }
  void Signal(int signal) { child_.Signal(signal); }
  int Wait(double max_s) { return child_.Wait(max_s); }
  bool started() const { return child_.started(); }

 private:
  test::ChildProcess child_;
};

class RobotSimBinaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(SimulatorPath())) {
      if (test::RunningUnderCi()) FAIL() << SimulatorPath() << " is not built";
      GTEST_SKIP() << SimulatorPath()
                   << " is not built (cmake --build ... --target mimic_robot_sim)";
    }
  }
  std::string Log() const { return dir_.Join("sim.log"); }
  int ExitStatusOf(const std::vector<std::string>& args) {
    SimProcess sim(args, Log());
    return sim.Wait(kMaxWait_s);
  }

  test::ScopedTempDir dir_{"robot_sim_binary"};
};

// A raw protocol exchange: sends `lines`, returns the answers that are not state messages.
std::vector<std::string> Exchange(int port, const std::vector<std::string>& lines) {
  std::string error;
  bool in_progress = false;
  UniqueFd fd = ConnectNonBlocking(RobotAddress{"127.0.0.1", port}, &in_progress, &error);
  pollfd w{fd.get(), POLLOUT, 0};
  ::poll(&w, 1, 1000);
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  SendBuffer send;
  send.Append(out);
  while (send.pending() > 0 && send.Flush(fd.get(), &error)) ::poll(&w, 1, 100);
  std::vector<std::string> answers;
  LineSplitter splitter(kMaxLineBytes);
  const core::Timestamp_ns start_ns = SteadyNow_ns();
  while (answers.size() < lines.size() && SecondsSince(start_ns) < kMaxWait_s) {
    pollfd r{fd.get(), POLLIN, 0};
    if (::poll(&r, 1, 50) <= 0) continue;
    char chunk[4096];
    const ssize_t n = ::recv(fd.get(), chunk, sizeof(chunk), 0);
    if (n <= 0) break;
    splitter.Append(std::string_view(chunk, static_cast<std::size_t>(n)));
    std::string line;
    while (splitter.Next(&line) == LineSplitter::Result::kLine) {
      if (line.find("\"type\":\"state\"") == std::string::npos) answers.push_back(line);
    }
  }
  return answers;
}

TEST_F(RobotSimBinaryTest, AnswersMalformedCommandsWithNacksStaysUpAndExitsCleanlyOnSigterm) {
  const std::string state_csv = dir_.Join("state.csv");
  SimProcess sim(
      {"--listen", "127.0.0.1:0", "--state_csv", state_csv, "--config", "configs/robot_sim.yaml"},
      Log());
  ASSERT_TRUE(sim.started());
  const int port = sim.Port();
  ASSERT_GT(port, 0);
  const std::vector<std::string> answers =
      Exchange(port, {R"({"type":"hello","protocol":"mimic-robot","version":1,"client":"t"})",
                      "{{{{", R"({"type":"move_to","seq":1,"x":"far","y":0,"max_speed":0.3})",
                      R"({"type":"head","seq":2,"pan":9,"tilt":0})",
                      R"({"type":"move_to","seq":3,"x":0.5,"y":0,"max_speed":0.3})"});
  ASSERT_EQ(answers.size(), 5u);
  EXPECT_THAT(answers[0], HasSubstr(R"("type":"hello")"));
  EXPECT_THAT(answers[1], HasSubstr(R"({"type":"nack","seq":-1,"reason":"malformed)"));
  EXPECT_THAT(answers[2], HasSubstr(R"({"type":"nack","seq":1,"reason":"wrong_type: x)"));
  EXPECT_THAT(answers[3], HasSubstr(R"({"type":"nack","seq":2,"reason":"out_of_range: pan 9)"));
  EXPECT_EQ(answers[4], R"({"type":"ack","seq":3})");
  // Still up after all that: a new client is served.
  EXPECT_EQ(
      Exchange(port, {R"({"type":"hello","protocol":"mimic-robot","version":1,"client":"t2"})"})
          .size(),
      1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sim.Signal(SIGTERM);
  EXPECT_EQ(sim.Wait(kMaxWait_s), 0);
  core::TableReader reader(state_csv, ',');
  int rows = 0;
  while (reader.Next()) ++rows;
  EXPECT_GE(rows, 5);
}

TEST_F(RobotSimBinaryTest, KilledMidRunTheLinkCarriesOnAndReconnectsWhenItReturns) {
  auto sim =
      std::make_unique<SimProcess>(std::vector<std::string>{"--listen", "127.0.0.1:0"}, Log());
  const int port = sim->Port();
  ASSERT_GT(port, 0);
  LinkOptions o;
  o.address = "tcp://127.0.0.1:" + std::to_string(port);
  o.reconnect_min_s = 0.05;
  o.reconnect_max_s = 0.2;
  TcpRobotLink link(o, PolicyCommandLimits(PolicyOptions()), "test");
  ASSERT_TRUE(WaitFor([&] { return link.connected(); }));
  ASSERT_TRUE(link.Send(RobotCommand::MoveTo(2.0, 0.0, 0.3), 0).queued);
  ASSERT_TRUE(WaitFor([&] {
    link.KeepAlive();
    const auto s = link.LatestState();
    return s && s->reported.moving;
  }));

  sim.reset();  // SIGKILL: no goodbye, the kernel just closes its socket
  ASSERT_TRUE(WaitFor([&] {
    link.KeepAlive();
    return !link.connected();
  }));
  // Estimation goes on: commands are accepted, without blocking, while the robot is gone.
  long blocked = 0;
  for (int i = 0; i < 50; ++i) {
    const long before = VoluntaryContextSwitches();
    ASSERT_TRUE(link.Send(RobotCommand::Head(0.01 * i, 0.0), SteadyNow_ns()).queued);
    blocked += VoluntaryContextSwitches() - before;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(blocked, 0);

  SimProcess again({"--listen", "127.0.0.1:" + std::to_string(port)}, Log());
  ASSERT_EQ(again.Port(), port);
  ASSERT_TRUE(WaitFor([&] {
    link.KeepAlive();
    return link.connected();
  }));
  // The new robot gets the latest move again and drives.
  ASSERT_TRUE(WaitFor([&] {
    link.KeepAlive();
    const auto s = link.LatestState();
    return s && s->reported.moving && s->reported.pan_rad > 0.0;
  }));
  EXPECT_EQ(link.Stats().connections, 2);
  EXPECT_TRUE(link.Shutdown());
}

TEST_F(RobotSimBinaryTest, BadInputExitsWithStatusTwo) {
  EXPECT_EQ(ExitStatusOf({"--listen", "nonsense"}), 2);
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--config", "/nonexistent.yaml"}), 2);
  const std::string typo = dir_.Join("typo.yaml");
  std::ofstream(typo) << "%YAML:1.0\nrobot_sim:\n  heartbeat_timout_s: 0.5\n";
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--config", typo}), 2);
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--duration_s", "-1"}), 2);
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "stray"}), 2);
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--state_csv", "/nonexistent/dir/state.csv"}),
            2);
}

TEST_F(RobotSimBinaryTest, AnAddressInUseIsAFailedRunNotBadInput) {
  SimProcess first({"--listen", "127.0.0.1:0"}, Log());
  const int port = first.Port();
  ASSERT_GT(port, 0);
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:" + std::to_string(port)}), 1);
}

TEST_F(RobotSimBinaryTest, DurationEndsTheRun) {
  const core::Timestamp_ns start_ns = SteadyNow_ns();
  EXPECT_EQ(ExitStatusOf({"--listen", "127.0.0.1:0", "--duration_s", "0.3"}), 0);
  EXPECT_LT(SecondsSince(start_ns), 2.0);
}

}  // namespace
}  // namespace mimic::robot
