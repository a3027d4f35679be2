// Teleoperation end to end (issue 6, acceptance): mimic_teleop against a simulated robot
// (tools/robot_sim's RobotServer in-process, or the mimic_teleop binary against it), on
// simulated datasets, with bounded waits:
// - the robot killed mid-run: estimation goes on over every frame, and the link reconnects
//   when the robot returns, which then gets its target again;
// - mimic_teleop --realtime stopped by SIGTERM: the robot is at a standstill within 0.5 s, the
//   run folder of what was processed is written, and its commands obey the policy;
// - paper_robot whole (about 60 s; scripts/demo.sh prints the same figure): the robot follows
//   the three motions and ends within 0.2 m of its start.

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <thread>

#include "core/dataset.h"
#include "core/trajectory.h"
#include "robot/clock.h"
#include "robot/command_check.h"
#include "robot/command_log.h"
#include "tests/child_process.h"
#include "tests/robot/wait_helpers.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/app_config.h"
#include "tools/robot_path/path_report.h"
#include "tools/robot_path/timed_comparison.h"
#include "tools/robot_sim/robot_server.h"
#include "tools/robot_sim/sim_options.h"
#include "tools/robot_sim/state_log.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"

extern char** environ;

namespace mimic::tools::teleop {
namespace {

namespace fs = std::filesystem;
using robot_sim::RobotServer;
using test::SecondsSince;
using test::WaitFor;

constexpr char kConfig[] = "configs/paper.yaml";
constexpr char kRobotConfig[] = "configs/robot_sim.yaml";
// Longer waits than the robot tests' kMaxWait_s: these follow a user walking in real time.
constexpr double kWalkWait_s = 10.0;
// The acceptance: a robot stopped within this after the teleoperation is.
constexpr double kStopWithin_s = 0.5;
// paper_robot's acceptance: the robot ends this close to where it started (Fig. 10).
constexpr double kEndNearStart_m = 0.2;
// The robot starts to move this soon after the frame of the first move sent: the frame is
// released at its time, estimated in ms, the command crosses loopback, and the robot logs its
// state every 50 ms (configs/robot_sim.yaml), with room for a loaded machine's scheduling.
constexpr double kFirstMoveWithin_s = 0.25;

std::unique_ptr<RobotServer> StartServer(int port, const std::string& state_csv = "") {
  auto server = std::make_unique<RobotServer>(
      robot_sim::LoadRobotSimConfig(kRobotConfig), robot::RobotAddress{"127.0.0.1", port},
      state_csv.empty() ? nullptr : std::make_unique<robot_sim::StateLog>(state_csv));
  server->Start();
  return server;
}

TeleopOptions RealtimeOptions(const std::string& dataset, const std::string& out, int port) {
  TeleopOptions o;
  o.dataset_dir = dataset;
  o.config_file = kConfig;
  o.out_dir = out;
  o.realtime = true;
  o.robot_address = "tcp://127.0.0.1:" + std::to_string(port);
  o.loop.progress_every_frames = 0;
  return o;
}

TEST(TeleopRobot, RobotKilledMidRunEstimationGoesOnAndTheLinkReconnectsWhenItReturns) {
  test::ScopedTempDir dir("teleop_reconnect");
  const std::string dataset_dir =
      test::SimulateInto(test::ForwardWalk(0.9, 5.0, 8.0), dir.Join("data"));
  auto server = StartServer(0);
  const int port = server->port();
  std::atomic<bool> stop{false};
  TeleopOutcome outcome;
  RunFolder run;
  std::thread teleop([&] {
    run = RunTeleop(RealtimeOptions(dataset_dir, dir.Join("run"), port), &stop, {}, &outcome);
  });
  // The robot gets its first target once the user has walked 0.2 m (about 2 s in).
  const bool first_target = WaitFor([&] { return server->ModelState().has_target; }, kWalkWait_s);
  if (first_target) {
    server.reset();  // the robot goes away: its sockets close
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    server = StartServer(port);
  }
  const bool target_again =
      first_target && WaitFor([&] { return server->ModelState().has_target; }, kWalkWait_s);
  if (!target_again) stop.store(true);
  teleop.join();
  ASSERT_TRUE(first_target);
  ASSERT_TRUE(target_again) << "the returned robot got no target";

  const core::Dataset dataset = core::LoadDataset(dataset_dir);
  EXPECT_EQ(outcome.ended, LoopEnd::kEndOfData);
  EXPECT_EQ(outcome.frames, static_cast<int>(dataset.frames.size())) << "estimation stopped";
  EXPECT_EQ(outcome.unhealthy_frames, 0);
  EXPECT_GE(outcome.link.connections, 2);
  // The estimate went on through the outage: it ends where the user did.
  const Eigen::Vector3d truth_end = dataset.ground_truth.back().pose.p_RB;
  EXPECT_LT((run.trajectory.back().p_RB - truth_end).norm(), 0.1);
  const AppConfig config = LoadAppConfig(kConfig);
  EXPECT_THAT(robot::CheckCommands(run.commands, config.robot), ::testing::IsEmpty());
  EXPECT_TRUE(outcome.robot_acked_shutdown);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string TeleopPath() { return test::BinaryPath("mimic_teleop"); }

// mimic_teleop as a child process; killed (if still running) when this goes away.
class TeleopProcess {
 public:
  TeleopProcess(const std::vector<std::string>& args, const std::string& log_path)
      : child_(TeleopPath(), args, log_path) {}
  void Signal(int signal) { child_.Signal(signal); }
  int Wait(double max_s) { return child_.Wait(max_s); }
  bool started() const { return child_.started(); }

 private:
  test::ChildProcess child_;
};

TEST(TeleopRobot, SigtermToARealtimeRunStopsTheRobotWithinHalfASecond) {
  if (!fs::exists(TeleopPath())) {
    if (test::RunningUnderCi()) FAIL() << TeleopPath() << " is not built";
    GTEST_SKIP() << TeleopPath() << " is not built (cmake --build ... --target mimic_teleop)";
  }
  test::ScopedTempDir dir("teleop_sigterm");
  const std::string dataset_dir =
      test::SimulateInto(test::ForwardWalk(0.9, 5.0, 8.0), dir.Join("data"));
  auto server = StartServer(0);
  const std::string run_dir = dir.Join("run");
  TeleopProcess teleop({"--dataset", dataset_dir, "--config", kConfig, "--out", run_dir,
                        "--realtime", "--robot", "tcp://127.0.0.1:" + std::to_string(server->port())},
                       dir.Join("teleop.log"));
  ASSERT_TRUE(teleop.started());
  // Stop it while the robot drives (it reaches 0.2 m/s 0.4 s after its first target).
  const double driving_mps = 0.2;
  ASSERT_TRUE(WaitFor([&] { return server->ModelState().v_mps >= driving_mps; }, kWalkWait_s))
      << "the robot never drove; mimic_teleop's log:\n" << ReadText(dir.Join("teleop.log"));
  const core::Timestamp_ns signal_ns = robot::SteadyNow_ns();
  teleop.Signal(SIGTERM);
  ASSERT_TRUE(WaitFor([&] { return !server->ModelState().moving(); }, test::kMaxWait_s));
  const double standstill_s = SecondsSince(signal_ns);
  std::cout << "[ measured ] SIGTERM -> robot at a standstill after " << standstill_s << " s\n";
  RecordProperty("sigterm_standstill_s", std::to_string(standstill_s));
  EXPECT_LE(standstill_s, kStopWithin_s);
  EXPECT_EQ(teleop.Wait(test::kMaxWait_s), 128 + SIGTERM);

  // The run folder of what was processed, with the shutdown stop last.
  const RunFolder run = ReadRunFolder(run_dir);
  const core::Dataset dataset = core::LoadDataset(dataset_dir);
  EXPECT_GT(run.trajectory.size(), 0u);
  EXPECT_LT(run.trajectory.size(), dataset.frames.size());
  ASSERT_FALSE(run.commands.empty());
  EXPECT_EQ(run.commands.back().command.kind, robot::CommandKind::kStop);
  EXPECT_EQ(run.commands.back().reason, robot::DecisionReason::kShutdown);
  const AppConfig config = LoadAppConfig(kConfig);
  EXPECT_THAT(robot::CheckCommandsCsv(run_dir + "/commands.csv", config.robot),
              ::testing::IsEmpty());
  EXPECT_FALSE(fs::exists(run_dir + ".partial"));
}

TEST(TeleopRobot, PaperRobotTheRobotFollowsTheThreeMotionsAndEndsNearItsStart) {
  test::ScopedTempDir dir("teleop_paper_robot");
  const std::string dataset_dir = test::SimulateInto(
      simulate::LoadScenario(test::kPaperRobotScenario), dir.Join("data"));
  const std::string state_csv = dir.Join("state.csv");
  auto server = StartServer(0, state_csv);
  TeleopOutcome outcome;
  const RunFolder run =
      RunTeleop(RealtimeOptions(dataset_dir, dir.Join("run"), server->port()), nullptr, {}, &outcome);
  server.reset();
  ASSERT_EQ(outcome.ended, LoopEnd::kEndOfData);

  robot_path::Path2 robot_WE;
  for (const auto& row : robot_sim::ReadStateLog(state_csv)) robot_WE.push_back(row.p_WE_m);
  const core::Dataset dataset = core::LoadDataset(dataset_dir);
  const robot_path::Path2 user_WE = robot_path::UserPathInWE(core::PosesOf(dataset.ground_truth));
  const robot_path::PathSummary robot = robot_path::Summarize(robot_WE);
  std::cout << "[ measured ] robot ends " << robot.end_from_start_m << " m from its start ("
            << robot.end_WE_m.transpose() << "), path " << robot.length_m << " m\n";
  RecordProperty("robot_end_from_start_m", std::to_string(robot.end_from_start_m));
  EXPECT_LT(robot.end_from_start_m, kEndNearStart_m);
  // The three motions: the robot passes near where the user was at the end of each (t = 9, 20
  // and 31 s; truth mapped into WE), to within the policy's 0.2 m step plus the estimate's
  // error.
  const AppConfig config = LoadAppConfig(kConfig);
  const double tolerance_m = config.robot.min_longitudinal_move_m + 0.1;
  for (const double t_s : {9.0, 20.0, 31.0}) {
    const core::Timestamp_ns t_ns =
        dataset.ground_truth.front().pose.t_ns + core::SecondsToNanoseconds(t_s);
    const auto it = std::lower_bound(
        dataset.ground_truth.begin(), dataset.ground_truth.end(), t_ns,
        [](const core::EurocGroundTruthSample& s, core::Timestamp_ns t) { return s.pose.t_ns < t; });
    ASSERT_NE(it, dataset.ground_truth.end());
    const Eigen::Vector2d user_end = robot::MoveTargetOf(it->pose.p_RB);
    EXPECT_LT(robot_path::DistanceToPath(user_end, robot_WE), tolerance_m) << "motion ending at " << t_s << " s";
  }
  const robot_path::PathDeviation d = robot_path::DeviationOf(user_WE, robot_WE);
  std::cout << "[ measured ] user's path to the robot's: mean " << d.mean_m << " m, max " << d.max_m
            << " m\n";
  EXPECT_THAT(robot::CheckCommands(run.commands, config.robot), ::testing::IsEmpty());

  // The clocks (summary.json's realtime_steady_minus_sensor_ns maps the dataset's time to the
  // robot's steady-clock log): the robot starts to move after the dataset time of the first
  // move sent, within a command's trip plus a state period (kFirstMoveWithin_s).
  const auto steady_minus_sensor_ns =
      static_cast<core::Timestamp_ns>(test::SummaryNumber(run, "realtime_steady_minus_sensor_ns"));
  const auto first_move = std::find_if(run.commands.begin(), run.commands.end(), [](const robot::CommandDecision& c) {
    return c.sent && c.command.kind == robot::CommandKind::kMove;
  });
  ASSERT_NE(first_move, run.commands.end());
  const auto states = robot_sim::ReadStateLog(state_csv);
  const auto first_moving = std::find_if(states.begin(), states.end(), [](const auto& row) { return row.moving; });
  ASSERT_NE(first_moving, states.end());
  const double start_after_s =
      core::NanosecondsToSeconds(first_moving->t_ns - steady_minus_sensor_ns - first_move->t_ns);
  std::cout << "[ measured ] the robot moves " << start_after_s << " s after the first move's frame\n";
  EXPECT_GE(start_after_s, 0.0);
  EXPECT_LT(start_after_s, kFirstMoveWithin_s);
  // In time: the robot drives the user's path seconds late (the policy's steps and rates), and
  // at that lag close to it.
  robot_path::TimedPath2 robot_timed;
  for (const auto& row : states) robot_timed.push_back({row.t_ns - steady_minus_sensor_ns, row.p_WE_m});
  robot_path::TimedPath2 user_timed;
  for (const auto& sample : dataset.ground_truth) {
    user_timed.push_back({sample.pose.t_ns, robot::MoveTargetOf(sample.pose.p_RB)});
  }
  const robot_path::TimedComparison timed = robot_path::CompareInTime(robot_timed, user_timed);
  std::cout << "[ measured ] robot against the user at the same moment: mean " << timed.mean_m << " m; lag "
            << timed.lag_s << " s (mean " << timed.mean_at_lag_m << " m at it)\n";
  EXPECT_GT(timed.lag_s, 0.0);
  EXPECT_LT(timed.lag_s, robot_path::LagSearchOptions{}.max_lag_s);
  EXPECT_LT(timed.mean_at_lag_m, tolerance_m);
}

}  // namespace
}  // namespace mimic::tools::teleop
