// commands.csv: written by the robot layer, read back exactly, and checked against the policy:
// a file the policy produced passes, and files broken in each way the check knows fail.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>

#include "core/error.h"
#include "robot/command_check.h"
#include "robot/command_log.h"
#include "robot/recording_robot_link.h"
#include "robot/robot_commander.h"
#include "tests/test_data.h"

namespace mimic::robot {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

constexpr double kFrameRate_hz = 30.0;

Eigen::Quaterniond Looking(double yaw_rad, double pitch_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitX()));
}

// A synthetic 40 s session at 30 Hz that exercises every rule: walking forward (for a while
// under a doubtful estimate), stepping sideways, looking around beyond the head's range,
// standing still, losing tracking, an unhealthy filter, a non-finite pose, a diverged
// estimate, an inconsistent filter between two doubtful spells, a late frame, then shutdown.
std::vector<PoseInput> SyntheticSession() {
  std::vector<PoseInput> poses;
  const int frames = static_cast<int>(40 * kFrameRate_hz);
  for (int frame = 0; frame < frames; ++frame) {
    const double t_s = frame / kFrameRate_hz;
    PoseInput pose;
    pose.t_ns = core::SecondsToNanoseconds(t_s);
    // Forward at 0.25 m/s for 10 s, then 2 m sideways to the left, then back toward the start.
    const double z_m = t_s < 10 ? 0.25 * t_s : (t_s < 20 ? 2.5 : 2.5 - 0.2 * (t_s - 20));
    const double x_m = t_s < 10 ? 0.0 : (t_s < 20 ? 0.2 * (t_s - 10) : 2.0 - 0.1 * (t_s - 20));
    pose.p_WI_m = Eigen::Vector3d(x_m, 0.05 * std::sin(t_s), z_m);
    // Looking around, well past the head's +-90 deg and +-30 deg now and then.
    pose.q_WI = Looking(2.0 * std::sin(0.3 * t_s), 0.7 * std::sin(0.5 * t_s));
    if (t_s >= 4 && t_s < 8) pose.health = EstimateHealth::kDoubtful;
    if (t_s >= 25 && t_s < 27) pose.health = EstimateHealth::kTrackingLost;
    if (t_s >= 29 && t_s < 29.5) pose.health = EstimateHealth::kFilterUnhealthy;
    if (frame == static_cast<int>(31 * kFrameRate_hz))
      pose.p_WI_m.z() = std::numeric_limits<double>::quiet_NaN();
    if (t_s >= 33 && t_s < 33.3) pose.p_WI_m.z() = 50.0;  // diverged
    if (t_s >= 35 && t_s < 38) pose.health = EstimateHealth::kDoubtful;
    if (t_s >= 36 && t_s < 36.5) pose.health = EstimateHealth::kInconsistent;
    poses.push_back(pose);
  }
  // A late frame, arriving after a newer one.
  PoseInput late = poses[poses.size() - 10];
  poses.insert(poses.end() - 5, late);
  return poses;
}

class CommandLogTest : public ::testing::Test {
 protected:
  // Runs the session through the commander (policy, log, link) into commands.csv.
  void RunSession() {
    CommandLogWriter log(path_);
    RobotCommander commander(options_, &link_, &log);
    const std::vector<PoseInput> session = SyntheticSession();
    for (const PoseInput& pose : session) commander.OnPose(pose, 0);
    commander.Shutdown(session.back().t_ns);
    // A caller that keeps its own record (mimic_teleop's run folder) gets the stop too.
    EXPECT_EQ(commander.last_decisions().size(), 1u);
    EXPECT_EQ(commander.last_decisions().front().command.kind, CommandKind::kStop);
    EXPECT_EQ(commander.last_decisions().front().reason, DecisionReason::kShutdown);
    log.Commit();
  }

  // The violations of `decisions` written to a file and checked.
  std::vector<std::string> CheckWritten(const std::vector<CommandDecision>& decisions) {
    const std::string path = dir_.Join("edited.csv");
    WriteCommandsCsv(path, decisions);
    return CheckCommandsCsv(path, options_);
  }

  // The index of the n-th (0-based) decision matching `kind` and `sent`.
  static std::size_t Nth(const std::vector<CommandDecision>& d, CommandKind kind, bool sent,
                         int n) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d[i].command.kind == kind && d[i].sent == sent && n-- == 0) return i;
    }
    ADD_FAILURE() << "no such decision";
    return 0;
  }

  test::ScopedTempDir dir_{"command_log"};
  std::string path_ = dir_.Join("commands.csv");
  PolicyOptions options_;
  RecordingRobotLink link_{PolicyCommandLimits(options_)};
};

TEST_F(CommandLogTest, EveryCommandInCommandsCsvObeysThePolicy) {
  RunSession();
  EXPECT_THAT(CheckCommandsCsv(path_, options_), IsEmpty());

  // The session did exercise the rules.
  const std::vector<CommandDecision> d = ReadCommandsCsv(path_);
  std::map<std::string, int> sent;
  std::map<std::string, int> suppressed;
  for (const CommandDecision& c : d) ++(c.sent ? sent : suppressed)[DecisionReasonName(c.reason)];
  EXPECT_GE(sent["moved_longitudinal"], 5);
  EXPECT_GE(sent["moved_lateral"], 1);
  EXPECT_GE(sent["resume_after_stop"], 2);
  EXPECT_GE(sent["head_period"], 10);
  EXPECT_GE(sent["head_clamped"], 10);
  for (const char* stop : {"tracking_lost", "filter_unhealthy", "inconsistent", "non_finite_pose",
                           "outside_workspace", "shutdown"}) {
    EXPECT_EQ(sent[stop], 1) << stop;
  }
  // Moves under doubt went at 0.3 x 0.5 m/s (paper.yaml's max_speed_mps, doubtful_speed_scale),
  // the others at 0.3. After the inconsistent spell (36-36.5 s) the doubt that follows it to
  // 38 s holds the robot (resume_hold): it resumes only after resume_after_fault_s (1 s) of
  // tracking, at 39 s, at full speed.
  int slowed = 0;
  std::optional<core::Timestamp_ns> resumed_after_inconsistent_ns;
  for (const CommandDecision& c : d) {
    if (c.command.kind != CommandKind::kMove || !c.sent) continue;
    const bool doubtful = c.health == EstimateHealth::kDoubtful;
    EXPECT_DOUBLE_EQ(c.command.max_speed_mps, doubtful ? 0.15 : 0.3) << c.t_ns;
    slowed += doubtful;
    EXPECT_FALSE(doubtful && c.reason == DecisionReason::kResumeAfterStop) << "resumed under doubt";
    if (c.reason == DecisionReason::kResumeAfterStop && c.t_ns > core::SecondsToNanoseconds(36.0) &&
        !resumed_after_inconsistent_ns) {
      resumed_after_inconsistent_ns = c.t_ns;
    }
  }
  EXPECT_GE(slowed, 3);
  ASSERT_TRUE(resumed_after_inconsistent_ns.has_value());
  EXPECT_GE(*resumed_after_inconsistent_ns, core::SecondsToNanoseconds(38.0 + options_.resume_after_fault_s));
  EXPECT_LT(*resumed_after_inconsistent_ns, core::SecondsToNanoseconds(38.0 + options_.resume_after_fault_s + 0.1));
  // Each of the five estimator faults (lost, unhealthy, non-finite, outside the workspace,
  // inconsistent) was followed by 1 s of resume_hold (30 frames, move and head), the
  // inconsistent one by the doubt's 1.5 s too.
  EXPECT_GE(suppressed["resume_hold"], 2 * 5 * 30);
  EXPECT_GE(suppressed["rate_limit"], 100);
  EXPECT_GE(suppressed["below_threshold"], 100);
  EXPECT_EQ(suppressed["time_backwards"], 2);
  EXPECT_EQ(suppressed["link_rejected"], 0);

  // What the link received is exactly what the file says was sent (the shutdown stop is the
  // link's own, sent by Shutdown).
  std::vector<RobotCommand> sent_commands;
  for (const CommandDecision& c : d) {
    if (c.sent && c.reason != DecisionReason::kShutdown) sent_commands.push_back(c.command);
  }
  ASSERT_EQ(link_.commands().size(), sent_commands.size() + 1);
  for (std::size_t i = 0; i < sent_commands.size(); ++i) {
    EXPECT_EQ(link_.commands()[i].kind, sent_commands[i].kind) << i;
    EXPECT_EQ(link_.commands()[i].x_m, sent_commands[i].x_m) << i;
    EXPECT_EQ(link_.commands()[i].pan_rad, sent_commands[i].pan_rad) << i;
  }
  EXPECT_EQ(link_.commands().back().kind, CommandKind::kStop);
  EXPECT_TRUE(link_.shut_down());
}

TEST_F(CommandLogTest, FileReadsBackExactly) {
  RunSession();
  const std::vector<CommandDecision> first = ReadCommandsCsv(path_);
  const std::string copy = dir_.Join("copy.csv");
  WriteCommandsCsv(copy, first);
  const std::vector<CommandDecision> second = ReadCommandsCsv(copy);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(FormatCommandRow(first[i]), FormatCommandRow(second[i]));
  }
  std::ifstream in(path_);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, kCommandsCsvHeader);
}

TEST_F(CommandLogTest, RowsHaveTheDocumentedForm) {
  CommandDecision move;
  move.t_ns = 5;
  move.command = RobotCommand::MoveTo(0.2, -0.1, 0.3);
  move.has_values = true;
  move.sent = true;
  move.reason = DecisionReason::kMovedLongitudinal;
  EXPECT_EQ(FormatCommandRow(move), "5,move,0.2,-0.1,0.3,,,sent,moved_longitudinal,tracking");
  move.command.max_speed_mps = 0.15;
  move.health = EstimateHealth::kDoubtful;
  EXPECT_EQ(FormatCommandRow(move), "5,move,0.2,-0.1,0.15,,,sent,moved_longitudinal,doubtful");
  CommandDecision head;
  head.t_ns = 6;
  head.command = RobotCommand::Head(0.5, -0.25);
  head.has_values = true;
  head.reason = DecisionReason::kRateLimit;
  EXPECT_EQ(FormatCommandRow(head), "6,head,,,,0.5,-0.25,suppressed,rate_limit,tracking");
  CommandDecision stop;
  stop.t_ns = 7;
  stop.sent = true;
  stop.reason = DecisionReason::kTrackingLost;
  stop.health = EstimateHealth::kTrackingLost;
  EXPECT_EQ(FormatCommandRow(stop), "7,stop,,,,,,sent,tracking_lost,tracking_lost");
  stop.reason = DecisionReason::kInconsistent;
  stop.health = EstimateHealth::kInconsistent;
  EXPECT_EQ(FormatCommandRow(stop), "7,stop,,,,,,sent,inconsistent,inconsistent");
}

TEST_F(CommandLogTest, MalformedFilesAreRejectedByLine) {
  const auto error_of = [this](const std::string& row) {
    const std::string path = dir_.Join("bad.csv");
    std::ofstream(path) << kCommandsCsvHeader << "\n" << row << "\n";
    try {
      ReadCommandsCsv(path);
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_THAT(error_of("1,move,0.2,0,0.3,,,sent,moved_longitudinal"),
              HasSubstr(":2: row has 9 fields, expected 10"));
  EXPECT_THAT(error_of("1,jump,,,,,,sent,shutdown,tracking"), HasSubstr("kind 'jump'"));
  EXPECT_THAT(error_of("1,move,0.2,0,0.3,,,maybe,moved_longitudinal,tracking"),
              HasSubstr("decision 'maybe'"));
  EXPECT_THAT(error_of("1,move,0.2,0,0.3,,,sent,felt_like_it,tracking"),
              HasSubstr("reason 'felt_like_it'"));
  EXPECT_THAT(error_of("1,move,0.2,0,0.15,,,sent,moved_longitudinal,wobbly"),
              HasSubstr("health 'wobbly'"));
  EXPECT_THAT(error_of("1,move,nan,0,0.3,,,sent,moved_longitudinal,tracking"),
              HasSubstr("not finite"));
  EXPECT_THAT(error_of("1,move,x,0,0.3,,,sent,moved_longitudinal,tracking"),
              HasSubstr("not a number"));
  EXPECT_THAT(error_of("1,move,0.2,0,,,,sent,moved_longitudinal,tracking"),
              HasSubstr("needs all of"));
  EXPECT_THAT(error_of("1,move,,,,,,sent,moved_longitudinal,tracking"),
              HasSubstr("a sent move has no values"));
  EXPECT_THAT(error_of("1,head,0.1,,,0.1,0.1,sent,head_period,tracking"),
              HasSubstr("a head row has move values"));
  EXPECT_THAT(error_of("1,stop,,,,,,suppressed,shutdown,tracking"),
              HasSubstr("a stop is never suppressed"));
  EXPECT_THAT(error_of("1,stop,,,,0.1,0.1,sent,shutdown,tracking"),
              HasSubstr("a stop row has values"));
}

// Each way a file can break the policy is found (so the check can fail).
class BrokenCommandsTest : public CommandLogTest {
 protected:
  void SetUp() override {
    RunSession();
    good_ = ReadCommandsCsv(path_);
    ASSERT_THAT(CheckCommands(good_, options_), IsEmpty());
  }
  // The violations after `edit` changed a copy of the good decisions.
  template <typename Edit>
  std::vector<std::string> ViolationsAfter(Edit edit) {
    std::vector<CommandDecision> d = good_;
    edit(d);
    return CheckWritten(d);
  }
  std::vector<CommandDecision> good_;
};

MATCHER_P(AnyHas, text, "") {
  for (const std::string& s : arg) {
    if (s.find(text) != std::string::npos) return true;
  }
  *result_listener << "violations: " << ::testing::PrintToString(arg);
  return false;
}

TEST_F(BrokenCommandsTest, AMoveSentTooSoonAfterTheLast) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                // The first rate-limited move after the first sent one, sent after all.
                const std::size_t first = Nth(d, CommandKind::kMove, true, 0);
                for (std::size_t i = first + 1; i < d.size(); ++i) {
                  if (d[i].command.kind == CommandKind::kMove &&
                      d[i].reason == DecisionReason::kRateLimit) {
                    d[i].sent = true;
                    d[i].reason = DecisionReason::kMovedLongitudinal;
                    d[i].command.x_m = d[first].command.x_m + 0.5;
                    break;
                  }
                }
              }),
              AnyHas("below move_period_s"));
}

TEST_F(BrokenCommandsTest, AMoveSentBelowTheThresholds) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i =
                    Nth(d, CommandKind::kMove, false, 0);  // below_threshold at t 0
                ASSERT_EQ(d[i].reason, DecisionReason::kBelowThreshold);
                d[i].sent = true;
                d[i].reason = DecisionReason::kMovedLongitudinal;
              }),
              AnyHas("since the last target"));
}

TEST_F(BrokenCommandsTest, AHeadTargetOutsideTheRange) {
  EXPECT_THAT(ViolationsAfter([this](std::vector<CommandDecision>& d) {
                d[Nth(d, CommandKind::kHead, true, 3)].command.pan_rad = options_.pan_max_rad + 0.1;
              }),
              AnyHas("outside the head's range"));
}

TEST_F(BrokenCommandsTest, AMoveWithoutTheMaximumSpeed) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                d[Nth(d, CommandKind::kMove, true, 2)].command.max_speed_mps = 0.25;
              }),
              AnyHas("max_speed_mps 0.25, expected 0.3"));
}

TEST_F(BrokenCommandsTest, AMoveOutsideTheWorkspace) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                d[Nth(d, CommandKind::kMove, true, 2)].command.x_m = 12.0;
              }),
              AnyHas("out_of_range: x 12"));
}

TEST_F(BrokenCommandsTest, ANonFiniteValue) {
  const std::string path = dir_.Join("nan.csv");
  std::ofstream(path) << kCommandsCsvHeader << "\n"
                      << "0,head,,,,nan,0,sent,head_period,tracking\n";
  EXPECT_THAT(CheckCommandsCsv(path, options_), AnyHas("not finite"));
  std::vector<CommandDecision> d = good_;
  d[Nth(d, CommandKind::kHead, true, 0)].command.tilt_rad =
      std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(CheckCommands(d, options_), AnyHas("not finite"));
}

// The first sent move made under `health`, or d.size().
std::size_t FirstSentMoveUnder(const std::vector<CommandDecision>& d, EstimateHealth health) {
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i].command.kind == CommandKind::kMove && d[i].sent && d[i].health == health) return i;
  }
  ADD_FAILURE() << "no move sent under health " << EstimateHealthName(health);
  return d.size();
}

TEST_F(BrokenCommandsTest, AMoveUnderDoubtAtFullSpeed) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i = FirstSentMoveUnder(d, EstimateHealth::kDoubtful);
                ASSERT_LT(i, d.size());
                d[i].command.max_speed_mps = 0.3;
              }),
              AnyHas("max_speed_mps 0.3, expected 0.15 under health doubtful"));
}

TEST_F(BrokenCommandsTest, ASlowedMoveWithoutADoubt) {
  // The slowed speed is accepted only where the record says the estimate was doubtful.
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i = FirstSentMoveUnder(d, EstimateHealth::kDoubtful);
                ASSERT_LT(i, d.size());
                d[i].health = EstimateHealth::kTracking;
              }),
              AnyHas("max_speed_mps 0.15, expected 0.3 under health tracking"));
}

// The first move sent under the doubt re-sends the target slower (the robot may still be
// driving at the earlier speed); calling it a threshold move, or dropping it, is caught.
TEST_F(BrokenCommandsTest, ADoubtWithoutTheSlowDown) {
  const std::size_t first = FirstSentMoveUnder(good_, EstimateHealth::kDoubtful);
  ASSERT_LT(first, good_.size());
  ASSERT_EQ(good_[first].reason, DecisionReason::kSlowDown);
  EXPECT_THAT(ViolationsAfter([first](std::vector<CommandDecision>& d) {
                d[first].reason = DecisionReason::kMovedLongitudinal;
              }),
              AnyHas("its lower speed calls for slow_down"));
  EXPECT_THAT(ViolationsAfter([first](std::vector<CommandDecision>& d) {
                d[first].sent = false;
                d[first].reason = DecisionReason::kBelowThreshold;
              }),
              AnyHas("calls for slow_down"));
  // A slow_down whose speed did not fall.
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i = Nth(d, CommandKind::kMove, true, 1);
                ASSERT_EQ(d[i].health, EstimateHealth::kTracking);
                d[i].reason = DecisionReason::kSlowDown;
              }),
              AnyHas("the last move was not faster"));
}

// The index of the first decision with reason inconsistent (the stop).
std::size_t FirstInconsistent(const std::vector<CommandDecision>& d) {
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i].reason == DecisionReason::kInconsistent) return i;
  }
  ADD_FAILURE() << "no inconsistent decision";
  return 0;
}

TEST_F(BrokenCommandsTest, AnInconsistentFilterWithoutAStop) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t stop = FirstInconsistent(d);
                ASSERT_EQ(d[stop].command.kind, CommandKind::kStop);
                d.erase(d.begin() + static_cast<long>(stop));
              }),
              AnyHas("inconsistent without a stop before it"));
}

TEST_F(BrokenCommandsTest, AMoveSentWhileTheFilterIsInconsistent) {
  // A policy that ignored the verdict: the move goes out with an ordinary reason.
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                CommandDecision& move = d[FirstInconsistent(d) + 1];
                ASSERT_EQ(move.command.kind, CommandKind::kMove);
                move.sent = true;
                move.has_values = true;
                move.reason = DecisionReason::kResumeAfterStop;
                move.command = RobotCommand::MoveTo(0.0, 0.0, 0.3);
              }),
              AnyHas("health inconsistent requires reason inconsistent, not resume_after_stop"));
}

TEST_F(BrokenCommandsTest, AnInconsistentStopUnderAnotherHealth) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                d[FirstInconsistent(d)].health = EstimateHealth::kDoubtful;
              }),
              AnyHas("reason inconsistent under health doubtful"));
}

TEST_F(BrokenCommandsTest, ASuppressionThatWasNotNeeded) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i = Nth(d, CommandKind::kHead, true, 5);
                d[i].sent = false;
                d[i].reason = DecisionReason::kRateLimit;
              }),
              AnyHas("head_period_s had elapsed"));
}

TEST_F(BrokenCommandsTest, ASecondStopInOneFaultAndASendDuringIt) {
  std::vector<std::string> v = ViolationsAfter([](std::vector<CommandDecision>& d) {
    const std::size_t stop = Nth(d, CommandKind::kStop, true, 0);
    CommandDecision again = d[stop];
    again.t_ns = d[stop + 3].t_ns;
    d.insert(d.begin() + static_cast<long>(stop) + 3, again);
  });
  EXPECT_THAT(v, AnyHas("a second stop in the same fault"));
  v = ViolationsAfter([](std::vector<CommandDecision>& d) {
    CommandDecision& move = d[Nth(d, CommandKind::kStop, true, 0) + 1];
    move.sent = true;
    move.has_values = true;
    move.command = RobotCommand::MoveTo(0.0, 0.0, 0.3);
  });
  EXPECT_THAT(v, AnyHas("sent during tracking_lost"));
}

TEST_F(BrokenCommandsTest, AFaultWithoutAStop) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                d.erase(d.begin() + static_cast<long>(Nth(d, CommandKind::kStop, true, 0)));
              }),
              AnyHas("tracking_lost without a stop before it"));
}

TEST_F(BrokenCommandsTest, ResumingWithoutTheResumeRule) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                for (CommandDecision& c : d) {
                  if (c.reason == DecisionReason::kResumeAfterStop) {
                    c.reason = DecisionReason::kMovedLongitudinal;
                    break;
                  }
                }
              }),
              AnyHas("must have reason resume_after_stop"));
}

TEST_F(BrokenCommandsTest, AMoveSentDuringTheResumeHold) {
  // A policy that resumed at the first tracking pose after the loss.
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                for (CommandDecision& c : d) {
                  if (c.command.kind == CommandKind::kMove && c.reason == DecisionReason::kResumeHold) {
                    c.sent = true;
                    c.has_values = true;
                    c.reason = DecisionReason::kResumeAfterStop;
                    c.command = RobotCommand::MoveTo(2.5, 0.0, 0.3);
                    break;
                  }
                }
              }),
              AnyHas("sent before the estimate had been tracking for resume_after_fault_s"));
}

TEST_F(BrokenCommandsTest, AResumeHoldWithoutAFault) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i = Nth(d, CommandKind::kMove, false, 0);  // below_threshold at t 0
                d[i].reason = DecisionReason::kResumeHold;
                d[i].has_values = false;
              }),
              AnyHas("resume_hold without a fault before it"));
}

TEST_F(BrokenCommandsTest, SomethingSentAfterShutdown) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                CommandDecision late = d[Nth(d, CommandKind::kHead, true, 0)];
                late.t_ns = d.back().t_ns + 1;
                d.push_back(late);
              }),
              AnyHas("sent after the shutdown stop"));
}

TEST_F(BrokenCommandsTest, TimeGoingBackwards) {
  EXPECT_THAT(
      ViolationsAfter([](std::vector<CommandDecision>& d) { std::swap(d[10].t_ns, d[40].t_ns); }),
      AnyHas("timestamp goes backwards"));
}

TEST_F(BrokenCommandsTest, ACommandTheLinkRefused) {
  EXPECT_THAT(ViolationsAfter([](std::vector<CommandDecision>& d) {
                const std::size_t i = Nth(d, CommandKind::kHead, true, 1);
                d[i].sent = false;
                d[i].reason = DecisionReason::kLinkRejected;
              }),
              AnyHas("the link refused"));
}

TEST(CommandLog, ARunThatEndsInconsistentPassesWithItsShutdownStop) {
  // The shutdown stop carries the last pose's health, but its reason is the caller's.
  const PolicyOptions options;
  CommandPolicy policy(options);
  std::vector<CommandDecision> d;
  for (int frame = 0; frame < 60; ++frame) {
    PoseInput pose;
    pose.t_ns = core::SecondsToNanoseconds(frame / kFrameRate_hz);
    pose.p_WI_m = Eigen::Vector3d(0.0, 0.0, 0.5);
    if (frame >= 40) pose.health = EstimateHealth::kInconsistent;
    policy.Decide(pose, &d);
  }
  d.push_back(policy.Shutdown(d.back().t_ns));
  EXPECT_EQ(d.back().health, EstimateHealth::kInconsistent);
  EXPECT_THAT(CheckCommands(d, options), IsEmpty());
}

TEST(CommandLog, UnreadableFileIsOneViolationNamingIt) {
  EXPECT_THAT(CheckCommandsCsv("/nonexistent/commands.csv", PolicyOptions()),
              Contains(HasSubstr("/nonexistent/commands.csv")));
}

}  // namespace
}  // namespace mimic::robot
