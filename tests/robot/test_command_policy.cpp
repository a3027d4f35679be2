// The command policy (paper Sec. IV.C, docs/robot.md): frame mapping, thresholds, rates, head
// clamps, and stopping on a bad estimate.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <utility>

#include "core/rotation.h"
#include "robot/command_check.h"
#include "robot/command_policy.h"

namespace mimic::robot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFrameRate_hz = 30.0;  // the paper's camera rate

// q^WI whose optical axis has the given yaw (about y^W, + left) and pitch (+ up).
Eigen::Quaterniond Looking(double yaw_rad, double pitch_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitX()));
}

core::Timestamp_ns FrameTime(int frame) {
  return core::SecondsToNanoseconds(frame / kFrameRate_hz);
}

PoseInput Pose(core::Timestamp_ns t_ns, const Eigen::Vector3d& p_WI_m,
               const Eigen::Quaterniond& q_WI = Eigen::Quaterniond::Identity(),
               EstimateHealth health = EstimateHealth::kTracking) {
  PoseInput pose;
  pose.t_ns = t_ns;
  pose.p_WI_m = p_WI_m;
  pose.q_WI = q_WI;
  pose.health = health;
  return pose;
}

// The interface at shoulder height (y^W = 0), at horizontal (x^W, z^W).
Eigen::Vector3d At(double x_W_m, double z_W_m) { return Eigen::Vector3d(x_W_m, 0.0, z_W_m); }

const CommandDecision* Find(const std::vector<CommandDecision>& decisions, CommandKind kind) {
  for (const CommandDecision& d : decisions) {
    if (d.command.kind == kind) return &d;
  }
  return nullptr;
}

class PolicyTest : public ::testing::Test {
 protected:
  // The move decision for a pose at time t_s (seconds from the start), looking straight ahead.
  CommandDecision Move(double t_s, const Eigen::Vector3d& p_WI_m,
                       EstimateHealth health = EstimateHealth::kTracking) {
    return *Find(policy_.Decide(Pose(core::SecondsToNanoseconds(t_s), p_WI_m,
                                     Eigen::Quaterniond::Identity(), health)),
                 CommandKind::kMove);
  }
  CommandDecision Head(double t_s, const Eigen::Quaterniond& q_WI) {
    return *Find(policy_.Decide(Pose(core::SecondsToNanoseconds(t_s), At(0, 0), q_WI)),
                 CommandKind::kHead);
  }

  // A verdict that stops the robot, 0.1 s after a move (inside the move period, so the stop is
  // not rate-limited): one stop at once with `reason`, then for 2 s (past both periods and
  // thresholds) nothing sent and no second stop, whatever the pose says; when the health
  // returns, the resume rule, at full speed.
  void ExpectOneStopNothingWhileItLastsThenResume(EstimateHealth bad, DecisionReason reason) {
    ASSERT_TRUE(Move(0.0, At(0, 0.5)).sent);
    const std::vector<CommandDecision> first =
        policy_.Decide(Pose(core::SecondsToNanoseconds(0.1), At(0, 0.9), Looking(0, 0), bad));
    ASSERT_EQ(first.size(), 3u);
    EXPECT_EQ(first[0].command.kind, CommandKind::kStop);
    EXPECT_TRUE(first[0].sent);
    EXPECT_EQ(first[0].reason, reason);
    for (const CommandDecision& d : {first[1], first[2]}) {
      EXPECT_FALSE(d.sent);
      EXPECT_FALSE(d.has_values);
      EXPECT_EQ(d.reason, reason);
    }
    for (int i = 1; i <= 60; ++i) {
      const std::vector<CommandDecision> more = policy_.Decide(Pose(
          core::SecondsToNanoseconds(0.1 + i / kFrameRate_hz), At(0, 3.0), Looking(0.5, 0), bad));
      ASSERT_EQ(more.size(), 2u);
      for (const CommandDecision& d : more) {
        EXPECT_FALSE(d.sent);
        EXPECT_EQ(d.reason, reason);
      }
    }
    // Back: after a fault of the estimate, held until it has been tracking for
    // resume_after_fault_s (1 s) ...; the wait for the known features has no hold (the
    // bootstrap's probation follows it).
    const double back_s = 3.0;
    const double hold_s = StartsResumeHold(reason, bad) ? options_.resume_after_fault_s : 0.0;
    for (double t_s = back_s; t_s < back_s + hold_s - 1e-9; t_s += 1.0 / kFrameRate_hz) {
      const std::vector<CommandDecision> held =
          policy_.Decide(Pose(core::SecondsToNanoseconds(t_s), At(0, 0.55), Looking(0.5, 0)));
      ASSERT_EQ(held.size(), 2u);
      for (const CommandDecision& d : held) {
        EXPECT_FALSE(d.sent) << t_s;
        EXPECT_FALSE(d.has_values);
        EXPECT_EQ(d.reason, DecisionReason::kResumeHold) << t_s;
      }
    }
    // ... then the robot, which halted short of its 0.5 m target, gets the next move even
    // though the user is only 0.05 m from that target (the threshold is 0.2 m).
    const CommandDecision resumed = Move(back_s + hold_s, At(0, 0.55));
    EXPECT_TRUE(resumed.sent);
    EXPECT_EQ(resumed.reason, DecisionReason::kResumeAfterStop);
    EXPECT_EQ(resumed.command.x_m, 0.55);
    EXPECT_EQ(resumed.command.max_speed_mps, 0.3);
    // Then the thresholds apply again.
    EXPECT_EQ(Move(6.0, At(0, 0.6)).reason, DecisionReason::kBelowThreshold);
  }

  PolicyOptions options_;
  CommandPolicy policy_{options_};
};

TEST(PolicyFrames, MoveTargetIsZAndXOfTheInterface) {
  // (x^WE, y^WE) = (z^W, x^W): forward is forward, and x^W (the user's left) is y^WE (left).
  EXPECT_EQ(MoveTargetOf(Eigen::Vector3d(0.3, 0.1, 1.2)), Eigen::Vector2d(1.2, 0.3));
  EXPECT_EQ(MoveTargetOf(Eigen::Vector3d(-0.8, -0.2, 0.0)), Eigen::Vector2d(0.0, -0.8));
}

TEST(PolicyFrames, RobotRepeatsTheUsersDisplacementFromOnePointFiveMetresToTheRight) {
  const PolicyOptions options;
  // At the start both are at their origins: the robot stands 1.5 m to the user's right (-x^W),
  // on the floor (y^W = -1.5).
  EXPECT_EQ(RobotPositionInW(MoveTargetOf(At(0, 0)), options), Eigen::Vector3d(-1.5, -1.5, 0.0));
  // Wherever the user goes, the robot's target in W is the same spot shifted 1.5 m right and
  // down to the floor: the robot follows the motion, beside the user.
  for (const Eigen::Vector3d& p_WI_m : {At(0.0, 2.0), At(0.8, 0.0), At(-1.0, 3.5), At(0.4, -0.7)}) {
    const Eigen::Vector3d robot_W_m = RobotPositionInW(MoveTargetOf(p_WI_m), options);
    EXPECT_TRUE(robot_W_m.isApprox(p_WI_m + Eigen::Vector3d(-1.5, -1.5, 0.0)))
        << p_WI_m.transpose();
  }
}

TEST_F(PolicyTest, NoMoveBeforeTheUserHasMovedTheRobotStartsWhereTheUserDoes) {
  const CommandDecision d = Move(0.0, At(0, 0));
  EXPECT_FALSE(d.sent);
  EXPECT_EQ(d.reason, DecisionReason::kBelowThreshold);
}

TEST_F(PolicyTest, LongitudinalThresholdIsInclusiveAtPointTwoMetres) {
  EXPECT_FALSE(Move(0.0, At(0, 0.2 - 1e-6)).sent);
  const CommandDecision d = Move(0.1, At(0, 0.2));
  EXPECT_TRUE(d.sent);
  EXPECT_EQ(d.reason, DecisionReason::kMovedLongitudinal);
  EXPECT_EQ(d.command.kind, CommandKind::kMove);
  EXPECT_EQ(d.command.x_m, 0.2);
  EXPECT_EQ(d.command.y_m, 0.0);
}

TEST_F(PolicyTest, LateralThresholdIsInclusiveAtPointEightMetres) {
  const CommandDecision under = Move(0.0, At(0.8 - 1e-6, 0.2 - 1e-6));
  EXPECT_FALSE(under.sent);
  EXPECT_EQ(under.reason, DecisionReason::kBelowThreshold);
  const CommandDecision d = Move(0.1, At(0.8, 0));
  EXPECT_TRUE(d.sent);
  EXPECT_EQ(d.reason, DecisionReason::kMovedLateral);
  EXPECT_EQ(d.command.y_m, 0.8);
}

TEST_F(PolicyTest, ThresholdsCountBothDirections) {
  EXPECT_EQ(Move(0.0, At(0, -0.2)).reason, DecisionReason::kMovedLongitudinal);  // backwards
  EXPECT_EQ(Move(2.0, At(-0.8, -0.2)).reason, DecisionReason::kMovedLateral);    // to the right
}

TEST_F(PolicyTest, ThresholdsAreMeasuredFromTheLastTargetSentNotTheLastPose) {
  ASSERT_TRUE(Move(0.0, At(0, 0.5)).sent);
  // Creeping on: 0.19 m beyond the last target is not enough, however long it takes.
  EXPECT_FALSE(Move(2.0, At(0, 0.69)).sent);
  EXPECT_FALSE(Move(4.0, At(0, 0.69)).sent);
  // Rounding does not hide an exact threshold: 0.7 - 0.5 is 0.19999999999999996.
  ASSERT_LT(0.7 - 0.5, 0.2);
  const CommandDecision d = Move(6.0, At(0, 0.7));
  EXPECT_TRUE(d.sent);
  EXPECT_EQ(d.command.x_m, 0.7);
}

TEST_F(PolicyTest, MovesAreSentAtMostOncePerMovePeriod) {
  const core::Timestamp_ns period_ns = core::SecondsToNanoseconds(options_.move_period_s);
  ASSERT_TRUE(policy_.Decide(Pose(0, At(0, 0.5)))[0].sent);
  const std::vector<CommandDecision> early =
      policy_.Decide(Pose(period_ns - kRateTolerance_ns - 1, At(0, 2.0)));
  EXPECT_FALSE(early[0].sent);
  EXPECT_EQ(early[0].reason, DecisionReason::kRateLimit);
  EXPECT_EQ(early[0].command.x_m, 2.0);  // the target it would have sent is recorded
  // Timestamps jitter: a frame up to kRateTolerance_ns early is on time.
  EXPECT_TRUE(policy_.Decide(Pose(period_ns - kRateTolerance_ns, At(0, 2.0)))[0].sent);
}

TEST_F(PolicyTest, AtThirtyHertzMovesGoEvery32FramesAndHeadsEvery16) {
  // The paper: moves every 32 frames, rotations every 16, while the user keeps walking.
  std::vector<int> move_frames;
  std::vector<int> head_frames;
  const double speed_mps = 1.0;
  for (int frame = 0; frame < 200; ++frame) {
    const double t_s = frame / kFrameRate_hz;
    for (const CommandDecision& d :
         policy_.Decide(Pose(FrameTime(frame), At(0, speed_mps * t_s)))) {
      if (!d.sent) continue;
      (d.command.kind == CommandKind::kMove ? move_frames : head_frames).push_back(frame);
    }
  }
  ASSERT_GE(move_frames.size(), 5u);
  for (std::size_t i = 1; i < move_frames.size(); ++i)
    EXPECT_EQ(move_frames[i] - move_frames[i - 1], 32);
  ASSERT_GE(head_frames.size(), 10u);
  EXPECT_EQ(head_frames[0], 0);
  for (std::size_t i = 1; i < head_frames.size(); ++i)
    EXPECT_EQ(head_frames[i] - head_frames[i - 1], 16);
}

TEST_F(PolicyTest, EveryMoveCarriesTheMaximumSpeed) {
  const CommandDecision d = Move(0.0, At(0, 1.0));
  ASSERT_TRUE(d.sent);
  EXPECT_EQ(d.command.max_speed_mps, 0.3);
}

TEST_F(PolicyTest, HeadFollowsYawAndPitch) {
  const CommandDecision d = Head(0.0, Looking(0.4, -0.2));
  ASSERT_TRUE(d.sent);
  EXPECT_EQ(d.reason, DecisionReason::kHeadPeriod);
  EXPECT_NEAR(d.command.pan_rad, 0.4, 1e-12);    // turned left: pan positive
  EXPECT_NEAR(d.command.tilt_rad, -0.2, 1e-12);  // looking down: tilt negative
  // The helper builds what the core's yaw/pitch read back.
  EXPECT_NEAR(core::InterfaceYaw_rad(Looking(0.4, -0.2)), 0.4, 1e-12);
}

TEST_F(PolicyTest, HeadTargetsOutsideTheRangeAreClampedToTheNearestReachableAngle) {
  const CommandDecision left = Head(0.0, Looking(2.5, 0.1));
  ASSERT_TRUE(left.sent);
  EXPECT_EQ(left.reason, DecisionReason::kHeadClamped);
  EXPECT_EQ(left.command.pan_rad, options_.pan_max_rad);
  EXPECT_NEAR(left.command.tilt_rad, 0.1, 1e-12);
  const CommandDecision down_right = Head(1.0, Looking(-2.0, -1.2));
  EXPECT_EQ(down_right.command.pan_rad, options_.pan_min_rad);
  EXPECT_EQ(down_right.command.tilt_rad, options_.tilt_min_rad);
  const CommandDecision up = Head(2.0, Looking(0.0, 1.0));
  EXPECT_EQ(up.command.tilt_rad, options_.tilt_max_rad);
}

TEST_F(PolicyTest, HeadIsRateLimited) {
  ASSERT_TRUE(Head(0.0, Looking(0.1, 0.0)).sent);
  const CommandDecision early = Head(options_.head_period_s - 0.01, Looking(0.3, 0.0));
  EXPECT_FALSE(early.sent);
  EXPECT_EQ(early.reason, DecisionReason::kRateLimit);
  EXPECT_TRUE(Head(options_.head_period_s, Looking(0.3, 0.0)).sent);
}

TEST_F(PolicyTest, LostTrackingStopsOnceAndSuppressesEverythingUntilItRecovers) {
  ExpectOneStopNothingWhileItLastsThenResume(EstimateHealth::kTrackingLost,
                                             DecisionReason::kTrackingLost);
}

TEST_F(PolicyTest, UnhealthyFilterStopsTheRobot) {
  const std::vector<CommandDecision> d =
      policy_.Decide(Pose(0, At(0, 0.5), Looking(0, 0), EstimateHealth::kFilterUnhealthy));
  ASSERT_NE(Find(d, CommandKind::kStop), nullptr);
  EXPECT_EQ(Find(d, CommandKind::kStop)->reason, DecisionReason::kFilterUnhealthy);
  EXPECT_FALSE(Find(d, CommandKind::kMove)->sent);
}

TEST_F(PolicyTest, ADoubtfulEstimateKeepsTheRobotFollowingAtTheScaledSpeed) {
  // configs/paper.yaml: max_speed_mps 0.3, doubtful_speed_scale 0.5.
  ASSERT_EQ(options_.max_speed_mps, 0.3);
  ASSERT_EQ(options_.doubtful_speed_scale, 0.5);
  constexpr double kDoubtfulSpeed_mps = 0.15;
  const std::vector<CommandDecision> d =
      policy_.Decide(Pose(0, At(0, 0.5), Looking(0.2, 0), EstimateHealth::kDoubtful));
  // No stop: a doubt slows the robot, it does not halt it.
  EXPECT_EQ(Find(d, CommandKind::kStop), nullptr);
  const CommandDecision* move = Find(d, CommandKind::kMove);
  ASSERT_TRUE(move->sent);
  EXPECT_EQ(move->reason, DecisionReason::kMovedLongitudinal);
  EXPECT_EQ(move->command.x_m, 0.5);
  EXPECT_DOUBLE_EQ(move->command.max_speed_mps, kDoubtfulSpeed_mps);
  EXPECT_EQ(move->health, EstimateHealth::kDoubtful);
  EXPECT_TRUE(Find(d, CommandKind::kHead)->sent);
  // Every move while the doubt lasts is slowed, the rate-limited ones' recorded speed too.
  const CommandDecision early = Move(0.5, At(0, 1.0), EstimateHealth::kDoubtful);
  EXPECT_EQ(early.reason, DecisionReason::kRateLimit);
  EXPECT_DOUBLE_EQ(early.command.max_speed_mps, kDoubtfulSpeed_mps);
  const CommandDecision next = Move(1.5, At(0, 1.0), EstimateHealth::kDoubtful);
  ASSERT_TRUE(next.sent);
  EXPECT_DOUBLE_EQ(next.command.max_speed_mps, kDoubtfulSpeed_mps);
  // Trusted again: full speed, and the thresholds count from the last target (no resume rule,
  // since the robot was never stopped).
  const CommandDecision trusted = Move(3.0, At(0, 1.3));
  ASSERT_TRUE(trusted.sent);
  EXPECT_EQ(trusted.reason, DecisionReason::kMovedLongitudinal);
  EXPECT_EQ(trusted.command.max_speed_mps, 0.3);
}

// A doubt that begins while the robot drives toward a full-speed target: the next move the rate
// allows re-sends the current target at the scaled speed, whatever the distance; after that
// the thresholds apply again.
TEST_F(PolicyTest, ADoubtSlowsTheMoveInFlight) {
  const CommandDecision fast = Move(0.0, At(0, 0.5));
  ASSERT_TRUE(fast.sent);
  EXPECT_EQ(fast.command.max_speed_mps, 0.3);
  // Inside the move period: rate-limited, even though the speed fell.
  const CommandDecision early = Move(0.5, At(0, 0.52), EstimateHealth::kDoubtful);
  EXPECT_EQ(early.reason, DecisionReason::kRateLimit);
  // 2 cm from the last target, far below the 0.2 m threshold: sent anyway, slower.
  const CommandDecision slowed = Move(1.5, At(0, 0.52), EstimateHealth::kDoubtful);
  ASSERT_TRUE(slowed.sent);
  EXPECT_EQ(slowed.reason, DecisionReason::kSlowDown);
  EXPECT_DOUBLE_EQ(slowed.command.max_speed_mps, 0.15);
  EXPECT_DOUBLE_EQ(slowed.command.x_m, 0.52);
  // Still doubtful and not moved: nothing more to send.
  const CommandDecision still = Move(3.0, At(0, 0.53), EstimateHealth::kDoubtful);
  EXPECT_FALSE(still.sent);
  EXPECT_EQ(still.reason, DecisionReason::kBelowThreshold);
}

TEST(PolicyDoubtful, TheScaleIsTheConfiguredOne) {
  PolicyOptions options;
  options.max_speed_mps = 0.4;
  options.doubtful_speed_scale = 0.25;
  CommandPolicy policy(options);
  const CommandDecision move = *Find(
      policy.Decide(Pose(0, At(0, 1.0), Looking(0, 0), EstimateHealth::kDoubtful)),
      CommandKind::kMove);
  ASSERT_TRUE(move.sent);
  EXPECT_DOUBLE_EQ(move.command.max_speed_mps, 0.1);  // 0.4 m/s x 0.25
}

TEST_F(PolicyTest, AnInconsistentFilterStopsAtOnceAndSendsNothingUntilHealthReturns) {
  ExpectOneStopNothingWhileItLastsThenResume(EstimateHealth::kInconsistent,
                                             DecisionReason::kInconsistent);
}

TEST_F(PolicyTest, AfterAnInconsistentFilterADoubtHoldsTheRobotAndABreakRestartsTheClock) {
  ASSERT_TRUE(Move(0.0, At(0, 0.5)).sent);
  ASSERT_EQ(policy_.Decide(Pose(core::SecondsToNanoseconds(0.5), At(0, 0.6), Looking(0, 0),
                                EstimateHealth::kInconsistent))[0]
                .reason,
            DecisionReason::kInconsistent);
  // The monitor still doubts, no longer condemns: not yet confirmed, so still held.
  EXPECT_EQ(Move(2.0, At(0, 0.6), EstimateHealth::kDoubtful).reason, DecisionReason::kResumeHold);
  // Tracking from 3 s, a doubt at 3.6 s breaks it: the second counts from 3.7 s.
  EXPECT_EQ(Move(3.0, At(0, 0.6)).reason, DecisionReason::kResumeHold);
  EXPECT_EQ(Move(3.6, At(0, 0.6), EstimateHealth::kDoubtful).reason, DecisionReason::kResumeHold);
  EXPECT_EQ(Move(3.7, At(0, 0.6)).reason, DecisionReason::kResumeHold);
  EXPECT_EQ(Move(4.6, At(0, 0.6)).reason, DecisionReason::kResumeHold);
  const CommandDecision resumed = Move(4.7, At(0, 0.6));
  ASSERT_TRUE(resumed.sent);
  EXPECT_EQ(resumed.reason, DecisionReason::kResumeAfterStop);
  EXPECT_DOUBLE_EQ(resumed.command.max_speed_mps, 0.3);
}

TEST(PolicyResume, WithoutAHoldTheRobotResumesAtTheFirstTrackingPose) {
  PolicyOptions options;
  options.resume_after_fault_s = 0.0;
  CommandPolicy policy(options);
  const auto move = [&](double t_s, EstimateHealth health) {
    return *Find(policy.Decide(Pose(core::SecondsToNanoseconds(t_s), At(0, 0.5), Looking(0, 0), health)),
                 CommandKind::kMove);
  };
  EXPECT_EQ(move(0.0, EstimateHealth::kTrackingLost).reason, DecisionReason::kTrackingLost);
  const CommandDecision resumed = move(0.1, EstimateHealth::kTracking);
  EXPECT_TRUE(resumed.sent);
  EXPECT_EQ(resumed.reason, DecisionReason::kResumeAfterStop);
}

TEST(PolicyResume, OnlyTheEstimatesFaultsHold) {
  for (const DecisionReason r : {DecisionReason::kTrackingLost, DecisionReason::kFilterUnhealthy,
                                 DecisionReason::kInconsistent, DecisionReason::kNonFinitePose,
                                 DecisionReason::kOutsideWorkspace}) {
    EXPECT_TRUE(StartsResumeHold(r, EstimateHealth::kTracking)) << DecisionReasonName(r);
  }
  EXPECT_FALSE(StartsResumeHold(DecisionReason::kOperatorStop, EstimateHealth::kTracking));
  EXPECT_FALSE(StartsResumeHold(DecisionReason::kWaitingForKnownFeatures,
                                EstimateHealth::kWaitingForKnownFeatures));
  EXPECT_FALSE(StartsResumeHold(DecisionReason::kShutdown, EstimateHealth::kTracking));
  // The operator's stop over a lost estimate: the loss still holds the resume.
  EXPECT_TRUE(StartsResumeHold(DecisionReason::kOperatorStop, EstimateHealth::kTrackingLost));
}

TEST_F(PolicyTest, WaitingForTheKnownFeaturesStopsTheRobot) {
  ExpectOneStopNothingWhileItLastsThenResume(EstimateHealth::kWaitingForKnownFeatures,
                                             DecisionReason::kWaitingForKnownFeatures);
}

// Issue 22: from the start, no move and no head command before the bootstrap is verified and
// its probation has passed. Waiting: one stop, then nothing; on probation: nothing and no
// stop, however far the (possibly spurious) estimate moves; verified: the head at once and the
// first move (the resume after the waiting stop). The check of commands.csv agrees.
TEST(PolicyBootstrap, NothingButAStopUntilTheBootstrapIsVerifiedAndHeld) {
  const PolicyOptions options;
  CommandPolicy policy(options);
  std::vector<CommandDecision> all;
  int frame = 0;
  const auto decide = [&](const Eigen::Vector3d& p_WI_m, EstimateHealth health) {
    const std::vector<CommandDecision> d =
        policy.Decide(Pose(FrameTime(frame++), p_WI_m, Looking(0.3, 0.1), health));
    all.insert(all.end(), d.begin(), d.end());
    return d;
  };
  for (int i = 0; i < 90; ++i) {  // 3 s waiting
    const std::vector<CommandDecision> d = decide(At(0, 0), EstimateHealth::kWaitingForKnownFeatures);
    for (const CommandDecision& c : d) {
      EXPECT_EQ(c.sent, i == 0 && c.command.kind == CommandKind::kStop) << "frame " << i;
      EXPECT_EQ(c.reason, DecisionReason::kWaitingForKnownFeatures);
    }
  }
  for (int i = 0; i < 30; ++i) {  // 1 s of probation, the estimate running off by 0.6 m
    const std::vector<CommandDecision> d =
        decide(At(0.02 * i, 0.02 * i), EstimateHealth::kVerifyingBootstrap);
    ASSERT_EQ(d.size(), 2u) << "no stop on probation";
    for (const CommandDecision& c : d) {
      EXPECT_FALSE(c.sent) << "frame " << i;
      EXPECT_EQ(c.reason, DecisionReason::kBootstrapHold);
    }
  }
  const std::vector<CommandDecision> verified = decide(At(0.0, 0.1), EstimateHealth::kTracking);
  ASSERT_EQ(verified.size(), 2u);
  EXPECT_TRUE(verified[0].sent);
  EXPECT_EQ(verified[0].reason, DecisionReason::kResumeAfterStop);
  EXPECT_TRUE(verified[1].sent);
  EXPECT_EQ(verified[1].reason, DecisionReason::kHeadPeriod);
  EXPECT_THAT(CheckCommands(all, options), ::testing::IsEmpty());

  // A bootstrap withdrawn in its probation: a stop again, then nothing.
  CommandPolicy withdrawn(options);
  withdrawn.Decide(Pose(FrameTime(0), At(0, 0), Looking(0, 0), EstimateHealth::kVerifyingBootstrap));
  const std::vector<CommandDecision> again =
      withdrawn.Decide(Pose(FrameTime(1), At(0, 0), Looking(0, 0), EstimateHealth::kWaitingForKnownFeatures));
  ASSERT_EQ(again.size(), 3u);
  EXPECT_EQ(again[0].command.kind, CommandKind::kStop);
  EXPECT_TRUE(again[0].sent);
  EXPECT_EQ(again[0].reason, DecisionReason::kWaitingForKnownFeatures);

  // The check refuses a head sent on probation, and a hold under any other health.
  std::vector<CommandDecision> forged = all;
  const auto hold = std::find_if(forged.begin(), forged.end(), [](const CommandDecision& d) {
    return d.reason == DecisionReason::kBootstrapHold && d.command.kind == CommandKind::kHead;
  });
  ASSERT_NE(hold, forged.end());
  hold->sent = true;
  EXPECT_THAT(CheckCommands(forged, options),
              ::testing::Contains(::testing::HasSubstr("a head sent during bootstrap_hold")));
  forged = all;
  forged.back().health = EstimateHealth::kVerifyingBootstrap;
  EXPECT_THAT(CheckCommands(forged, options),
              ::testing::Contains(::testing::HasSubstr("verifying_bootstrap requires reason bootstrap_hold")));
}

TEST_F(PolicyTest, ANonFinitePoseGivesNoCommandOnlyAStop) {
  const PoseInput bad_poses[] = {
      Pose(0, Eigen::Vector3d(kNaN, 0, 1)),
      Pose(1, Eigen::Vector3d(0, 0, std::numeric_limits<double>::infinity())),
      Pose(2, At(0, 1), Eigen::Quaterniond(kNaN, 0, 0, 0)),
      Pose(3, At(0, 1), Eigen::Quaterniond(0, 0, 0, 0)),
  };
  for (const PoseInput& pose : bad_poses) {
    CommandPolicy policy{PolicyOptions()};
    const std::vector<CommandDecision> d = policy.Decide(pose);
    ASSERT_EQ(d.size(), 3u);
    EXPECT_EQ(d[0].command.kind, CommandKind::kStop);
    EXPECT_EQ(d[0].reason, DecisionReason::kNonFinitePose);
    for (const CommandDecision& s : {d[1], d[2]}) {
      EXPECT_FALSE(s.sent);
      EXPECT_FALSE(s.has_values);
      EXPECT_EQ(s.reason, DecisionReason::kNonFinitePose);
    }
  }
}

TEST_F(PolicyTest, ATargetOutsideTheWorkspaceStopsTheRobot) {
  const std::vector<CommandDecision> d =
      policy_.Decide(Pose(0, At(0, options_.max_target_abs_m + 0.1)));
  EXPECT_EQ(d[0].command.kind, CommandKind::kStop);
  EXPECT_EQ(d[0].reason, DecisionReason::kOutsideWorkspace);
}

TEST_F(PolicyTest, PosesGoingBackInTimeAreIgnored) {
  ASSERT_TRUE(Move(1.0, At(0, 0.5)).sent);
  const std::vector<CommandDecision> d =
      policy_.Decide(Pose(core::SecondsToNanoseconds(0.5), At(0, 2.0)));
  ASSERT_EQ(d.size(), 2u);
  for (const CommandDecision& s : d) {
    EXPECT_FALSE(s.sent);
    EXPECT_EQ(s.reason, DecisionReason::kTimeBackwards);
  }
  // The rate limit still counts from 1.0 s.
  EXPECT_EQ(Move(1.5, At(0, 2.0)).reason, DecisionReason::kRateLimit);
}

TEST_F(PolicyTest, ShutdownStopsAndThenSendsNothing) {
  ASSERT_TRUE(Move(0.0, At(0, 0.5)).sent);
  const CommandDecision stop = policy_.Shutdown(core::SecondsToNanoseconds(0.2));
  EXPECT_EQ(stop.command.kind, CommandKind::kStop);
  EXPECT_TRUE(stop.sent);
  EXPECT_EQ(stop.reason, DecisionReason::kShutdown);
  for (const CommandDecision& d :
       policy_.Decide(Pose(core::SecondsToNanoseconds(5.0), At(0, 3.0)))) {
    EXPECT_FALSE(d.sent);
    EXPECT_EQ(d.reason, DecisionReason::kShutdown);
  }
}

TEST(PolicyProperty, NothingSentIsEverNonFiniteOrOutOfRange) {
  const PolicyOptions options;
  const CommandLimits limits = PolicyCommandLimits(options);
  CommandPolicy policy(options);
  std::mt19937 rng(7);
  std::normal_distribution<double> position_m(0.0, 6.0);  // often outside the workspace
  std::normal_distribution<double> angle_rad(0.0, 2.0);   // often outside the head's range
  std::uniform_int_distribution<int> event(0, 19);
  int sent = 0;
  for (int frame = 0; frame < 5000; ++frame) {
    PoseInput pose =
        Pose(FrameTime(frame), Eigen::Vector3d(position_m(rng), position_m(rng), position_m(rng)),
             Looking(angle_rad(rng), angle_rad(rng)));
    switch (event(rng)) {
      case 0: pose.p_WI_m.x() = kNaN; break;
      case 1: pose.health = EstimateHealth::kTrackingLost; break;
      case 2: pose.health = EstimateHealth::kFilterUnhealthy; break;
      case 3: pose.q_WI = Eigen::Quaterniond(0, 0, 0, 0); break;
      case 4: pose.health = EstimateHealth::kDoubtful; break;
      case 5: pose.health = EstimateHealth::kInconsistent; break;
      default: break;
    }
    for (const CommandDecision& d : policy.Decide(pose)) {
      if (!d.sent) continue;
      ++sent;
      EXPECT_EQ(ValidateCommand(d.command, limits), "") << "frame " << frame;
    }
  }
  EXPECT_GT(sent, 100);
}

TEST(PolicyReasons, NamesRoundTrip) {
  for (int i = 0; i <= static_cast<int>(DecisionReason::kBootstrapHold); ++i) {
    const auto reason = static_cast<DecisionReason>(i);
    DecisionReason back = DecisionReason::kRateLimit;
    ASSERT_TRUE(ParseDecisionReason(DecisionReasonName(reason), &back)) << i;
    EXPECT_EQ(back, reason);
  }
  DecisionReason r;
  EXPECT_FALSE(ParseDecisionReason("because", &r));
  EXPECT_TRUE(IsStopReason(DecisionReason::kInconsistent));
  EXPECT_EQ(DecisionReasonName(DecisionReason::kInconsistent), "inconsistent");
}

TEST(PolicyReasons, HealthNamesRoundTripAndOnlyTheBadOnesStop) {
  const std::pair<EstimateHealth, const char*> names[] = {
      {EstimateHealth::kTracking, "tracking"},
      {EstimateHealth::kTrackingLost, "tracking_lost"},
      {EstimateHealth::kFilterUnhealthy, "filter_unhealthy"},
      {EstimateHealth::kDoubtful, "doubtful"},
      {EstimateHealth::kInconsistent, "inconsistent"},
      {EstimateHealth::kWaitingForKnownFeatures, "waiting_for_known_features"},
      {EstimateHealth::kVerifyingBootstrap, "verifying_bootstrap"},
  };
  for (const auto& [health, name] : names) {
    EXPECT_EQ(EstimateHealthName(health), name);
    EstimateHealth back = EstimateHealth::kTracking;
    ASSERT_TRUE(ParseEstimateHealth(name, &back)) << name;
    EXPECT_EQ(back, health);
  }
  EstimateHealth h;
  EXPECT_FALSE(ParseEstimateHealth("fine", &h));
  EXPECT_EQ(HealthFault(EstimateHealth::kTracking), std::nullopt);
  EXPECT_EQ(HealthFault(EstimateHealth::kDoubtful), std::nullopt);
  EXPECT_EQ(HealthFault(EstimateHealth::kTrackingLost), DecisionReason::kTrackingLost);
  EXPECT_EQ(HealthFault(EstimateHealth::kFilterUnhealthy), DecisionReason::kFilterUnhealthy);
  EXPECT_EQ(HealthFault(EstimateHealth::kInconsistent), DecisionReason::kInconsistent);
  EXPECT_EQ(HealthFault(EstimateHealth::kWaitingForKnownFeatures), DecisionReason::kWaitingForKnownFeatures);
  EXPECT_EQ(HealthFault(EstimateHealth::kVerifyingBootstrap), std::nullopt);  // a hold, no stop
  EXPECT_TRUE(IsStopReason(DecisionReason::kWaitingForKnownFeatures));
  EXPECT_FALSE(IsStopReason(DecisionReason::kBootstrapHold));
}

}  // namespace
}  // namespace mimic::robot
