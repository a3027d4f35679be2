// The verified start on a whole run (issue 22): a short turned_away scene (the user turned
// away from the screen, then turning to it) through mimic_teleop's pipeline. Until the
// screen's corners are where the assumed start puts them nothing is tracked and the robot gets
// a stop only; no move and no head before the bootstrap is verified and its probation passed;
// then the estimate follows the truth.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/dataset.h"
#include "core/rotation.h"
#include "robot/command_check.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/app_config.h"
#include "tools/simulate/scenario.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kConfig[] = "configs/paper.yaml";
constexpr char kScenario[] = "configs/scenarios/turned_away.yaml";
// The short scene: turned away (yaw 180 deg) for kTurnStart_s, turning to the screen until
// kTurnEnd_s, standing facing it until kDuration_s (past the 1 s probation).
constexpr double kTurnStart_s = 1.0, kTurnEnd_s = 2.5, kDuration_s = 4.5;
constexpr double kFrameRate_hz = 30.0;
constexpr int kMaxBlurSubframes = 4;
// The estimate after the bootstrap against the truth (faults_clean's ATE max is 0.032 m).
constexpr double kMaxPositionError_m = 0.05;
// The truth's orientation at the bootstrap frame: within the check's 0.005 rad of the assumed
// start, plus the corner finder's error.
constexpr double kMaxStartOrientationError_rad = 0.01;

simulate::Scenario ShortTurnedAway() {
  simulate::Scenario s = simulate::LoadScenario(kScenario);
  s.duration_s = kDuration_s;
  simulate::WaypointOptions away = s.motion.waypoints.front();  // yaw 180 deg at the origin
  simulate::WaypointOptions still = away;
  still.t_s = kTurnStart_s;
  simulate::WaypointOptions facing = away;
  facing.t_s = kTurnEnd_s;
  facing.yaw_rad = 0.0;
  simulate::WaypointOptions end = facing;
  end.t_s = kDuration_s;
  s.motion.waypoints = {away, still, facing, end};
  // The fast turn would blur over up to 32 sub-frames; 4 keep the render short, and the
  // bootstrap happens once the turn has stopped.
  s.render.blur_max_subframes = kMaxBlurSubframes;
  return s;
}

TEST(TeleopBootstrap, TurnedAwayNothingButAStopUntilTheScreenIsVerifiedThenTracking) {
  test::ScopedTempDir dir("teleop_bootstrap");
  const std::string dataset_dir = test::SimulateInto(ShortTurnedAway(), dir.Join("data"));
  TeleopOptions options;
  options.dataset_dir = dataset_dir;
  options.config_file = kConfig;
  options.out_dir = dir.Join("run");
  options.loop.progress_every_frames = 0;
  TeleopOutcome outcome;
  const RunFolder run = RunTeleop(options, nullptr, {}, &outcome);
  const AppConfig config = LoadAppConfig(kConfig);
  const core::Dataset dataset = core::LoadDataset(dataset_dir);

  // Waited while turned away, bootstrapped facing the screen, verified 1 s later.
  ASSERT_TRUE(outcome.first_tracked_frame.has_value());
  ASSERT_TRUE(outcome.first_verified_frame.has_value());
  EXPECT_GE(*outcome.first_tracked_frame, static_cast<int>(kTurnStart_s * kFrameRate_hz));
  EXPECT_GE(outcome.waiting_frames, *outcome.first_tracked_frame);
  EXPECT_EQ(test::SummaryNumber(run, "waiting_frames"), outcome.waiting_frames);
  EXPECT_EQ(test::SummaryNumber(run, "bootstrap_verified_frame"), *outcome.first_verified_frame);
  // The bootstrap that was verified: the frame after the last one waited (an earlier one may
  // have been withdrawn in its probation).
  const core::Timestamp_ns verified_ns = run.trajectory[*outcome.first_verified_frame].t_ns;
  size_t bootstrap_frame = 0;
  for (const robot::CommandDecision& d : run.commands) {
    if (d.t_ns >= verified_ns || d.health != robot::EstimateHealth::kWaitingForKnownFeatures) continue;
    while (bootstrap_frame < run.trajectory.size() && run.trajectory[bootstrap_frame].t_ns <= d.t_ns) {
      ++bootstrap_frame;
    }
  }
  ASSERT_LT(bootstrap_frame, run.trajectory.size());
  const core::Timestamp_ns bootstrap_ns = run.trajectory[bootstrap_frame].t_ns;
  EXPECT_NEAR(core::NanosecondsToSeconds(verified_ns - bootstrap_ns), config.filter.bootstrap.probation_s,
              1.0 / kFrameRate_hz);
  const core::StampedPose truth_at_bootstrap = test::GroundTruthPoseAt(dataset, bootstrap_ns);
  EXPECT_LT(truth_at_bootstrap.q_RB.angularDistance(Eigen::Quaterniond::Identity()),
            kMaxStartOrientationError_rad);

  // Nothing but the one waiting stop before the bootstrap is verified; moves and heads after.
  int stops_before = 0, heads_after = 0;
  for (const robot::CommandDecision& d : run.commands) {
    if (d.t_ns < verified_ns) {
      if (d.command.kind == robot::CommandKind::kStop) {
        ++stops_before;
      } else {
        EXPECT_FALSE(d.sent) << robot::CommandKindName(d.command.kind) << " at " << d.t_ns;
      }
      EXPECT_EQ(d.health, d.t_ns < bootstrap_ns ? robot::EstimateHealth::kWaitingForKnownFeatures
                                                : robot::EstimateHealth::kVerifyingBootstrap)
          << d.t_ns;
    } else if (d.sent && d.command.kind == robot::CommandKind::kHead) {
      ++heads_after;
    }
  }
  EXPECT_EQ(stops_before, 1 + outcome.bootstrap_withdrawals);
  EXPECT_GT(heads_after, 0);
  EXPECT_THAT(robot::CheckCommands(run.commands, config.robot), ::testing::IsEmpty());

  // From the bootstrap on, the estimate is the user's pose.
  for (size_t k = bootstrap_frame; k < run.trajectory.size(); ++k) {
    const core::StampedPose& estimate = run.trajectory[k];
    EXPECT_LT((estimate.p_RB - test::GroundTruthPoseAt(dataset, estimate.t_ns).p_RB).norm(),
              kMaxPositionError_m)
        << "frame " << k;
  }
}

}  // namespace
}  // namespace mimic::tools::teleop
