// The operator's emergency stop (mimic_teleop --web, docs/operator-page.md) in the robot layer: the
// commander hands the link a stop at once and the policy withholds every move and head until
// the release; the first move after it is a resume_after_stop; commands.csv's check accepts
// such a record and still rejects a move sent during the stop.

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "robot/command_check.h"
#include "robot/command_policy.h"
#include "robot/recording_robot_link.h"
#include "robot/robot_commander.h"

namespace mimic::robot {
namespace {

constexpr double kFrameRate_hz = 30.0;
constexpr double kWalk_mps = 0.5;  // the user walks toward the screen (+z^W): a move every period

PoseInput Walking(int frame, EstimateHealth health = EstimateHealth::kTracking) {
  PoseInput pose;
  pose.t_ns = core::SecondsToNanoseconds(frame / kFrameRate_hz);
  pose.p_WI_m = Eigen::Vector3d(0.0, 0.0, kWalk_mps * frame / kFrameRate_hz);
  pose.health = health;
  return pose;
}

int CountKind(const std::vector<RobotCommand>& commands, std::size_t from, CommandKind kind) {
  int n = 0;
  for (std::size_t i = from; i < commands.size(); ++i) n += commands[i].kind == kind ? 1 : 0;
  return n;
}

class OperatorStopTest : public ::testing::Test {
 protected:
  // Frames [from, to) through the commander, their decisions kept.
  void Frames(int from, int to, EstimateHealth health = EstimateHealth::kTracking) {
    for (int f = from; f < to; ++f) {
      commander_.OnPose(Walking(f, health), 0);
      record_.insert(record_.end(), commander_.last_decisions().begin(),
                     commander_.last_decisions().end());
    }
  }

  const PolicyOptions options_;
  RecordingRobotLink link_{PolicyCommandLimits(options_)};
  RobotCommander commander_{options_, &link_, /*log=*/nullptr};
  std::vector<CommandDecision> record_;
};

TEST_F(OperatorStopTest, TheRobotGetsAStopAtOnceAndNoMotionUntilTheRelease) {
  Frames(0, 90);  // 3 s of walking: moves and heads go out
  ASSERT_GT(CountKind(link_.commands(), 0, CommandKind::kMove), 1);
  const std::size_t before = link_.commands().size();

  // From another thread, as the page's server does; no frame in between.
  bool engaged = false;
  std::thread page([&] { engaged = commander_.EngageOperatorStop(); });
  page.join();
  EXPECT_TRUE(engaged);
  EXPECT_TRUE(commander_.operator_stopped());
  ASSERT_EQ(link_.commands().size(), before + 1);
  EXPECT_EQ(link_.commands().back().kind, CommandKind::kStop);
  EXPECT_EQ(commander_.operator_stops_sent(), 1);
  EXPECT_FALSE(commander_.EngageOperatorStop()) << "engaged already: nothing more is sent";
  EXPECT_EQ(link_.commands().size(), before + 1);

  // 4 s of walking while stopped: past both periods and thresholds, yet nothing moves.
  const std::size_t first_stopped_row = record_.size();
  Frames(90, 210);
  EXPECT_EQ(CountKind(link_.commands(), before, CommandKind::kMove), 0);
  EXPECT_EQ(CountKind(link_.commands(), before, CommandKind::kHead), 0);
  // The policy's own record of it: one stop (operator_stop) at the first frame, then every move
  // and head withheld with that reason.
  ASSERT_EQ(record_[first_stopped_row].command.kind, CommandKind::kStop);
  EXPECT_EQ(record_[first_stopped_row].reason, DecisionReason::kOperatorStop);
  for (std::size_t i = first_stopped_row + 1; i < record_.size(); ++i) {
    EXPECT_FALSE(record_[i].sent) << "row " << i;
    EXPECT_EQ(record_[i].reason, DecisionReason::kOperatorStop) << "row " << i;
  }

  EXPECT_TRUE(commander_.ReleaseOperatorStop());
  EXPECT_FALSE(commander_.ReleaseOperatorStop());
  const std::size_t released_at = link_.commands().size();
  Frames(210, 211);
  ASSERT_FALSE(commander_.last_decisions().empty());
  const CommandDecision& move = commander_.last_decisions().front();
  EXPECT_EQ(move.command.kind, CommandKind::kMove);
  EXPECT_TRUE(move.sent);
  EXPECT_EQ(move.reason, DecisionReason::kResumeAfterStop);
  EXPECT_EQ(CountKind(link_.commands(), released_at, CommandKind::kMove), 1);

  EXPECT_TRUE(CheckCommands(record_, options_).empty());
}

TEST_F(OperatorStopTest, AStopDuringAFaultOverridesItsReasonWithoutASecondStop) {
  Frames(0, 40);
  Frames(40, 50, EstimateHealth::kTrackingLost);  // the policy's own stop
  const std::size_t before = link_.commands().size();
  ASSERT_EQ(link_.commands().back().kind, CommandKind::kStop);
  EXPECT_TRUE(commander_.EngageOperatorStop());  // the robot gets a stop again at once
  EXPECT_EQ(link_.commands().size(), before + 1);
  const std::size_t rows = record_.size();
  Frames(50, 60, EstimateHealth::kTrackingLost);
  for (std::size_t i = rows; i < record_.size(); ++i) {
    EXPECT_EQ(record_[i].command.kind == CommandKind::kStop, false) << "no second stop in the fault";
    EXPECT_EQ(record_[i].reason, DecisionReason::kOperatorStop);
  }
  EXPECT_TRUE(commander_.ReleaseOperatorStop());
  Frames(60, 70, EstimateHealth::kTrackingLost);  // still lost: its own reason again
  EXPECT_EQ(record_.back().reason, DecisionReason::kTrackingLost);
  // Tracking again: held for resume_after_fault_s (1 s, 30 frames), then the resume.
  Frames(70, 100);
  EXPECT_EQ(record_.back().reason, DecisionReason::kResumeHold);
  Frames(100, 101);
  EXPECT_EQ(commander_.last_decisions().front().reason, DecisionReason::kResumeAfterStop);
  EXPECT_TRUE(CheckCommands(record_, options_).empty());
}

TEST_F(OperatorStopTest, AfterTheShutdownTheStopSendsNothing) {
  Frames(0, 10);
  commander_.Shutdown(Walking(10).t_ns);
  const std::size_t n = link_.commands().size();
  EXPECT_FALSE(commander_.EngageOperatorStop());
  EXPECT_EQ(link_.commands().size(), n);
}

TEST(OperatorStopCheck, AMoveSentDuringTheOperatorsStopIsAViolation) {
  const PolicyOptions options;
  CommandPolicy policy(options);
  std::vector<CommandDecision> record;
  for (int f = 0; f < 60; ++f) {
    PoseInput pose = Walking(f);
    pose.operator_stop = f >= 30;
    policy.Decide(pose, &record);
  }
  ASSERT_TRUE(CheckCommands(record, options).empty());
  // Forge a sent move inside the stop.
  for (CommandDecision& d : record) {
    if (d.command.kind == CommandKind::kMove && d.reason == DecisionReason::kOperatorStop) {
      d.sent = true;
      break;
    }
  }
  const std::vector<std::string> violations = CheckCommands(record, options);
  ASSERT_FALSE(violations.empty());
  EXPECT_NE(violations.front().find("sent during operator_stop"), std::string::npos) << violations.front();
}

}  // namespace
}  // namespace mimic::robot
