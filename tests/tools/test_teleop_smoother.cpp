// mimic_teleop --smoother: the smoother runs beside the filter without touching it. The
// filter's poses with the smoother on are the very poses without it (the real-time path is
// untouched), the smoother keeps up with one window solve per keyframe at 5 or more keyframes
// per second of data, and its monitor's verdicts reach the run folder and the robot policy.

#include <gtest/gtest.h>

#include <set>

#include "robot/command_check.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/app_config.h"
#include "tools/teleop/replay.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kDuration_s = 6.0;
// The keyframe rule takes one at the latest every smoother.keyframes.max_interval_s (0.15 s).
constexpr double kMinKeyframesPerSecond = 5.0;
// The filter sets R^WO over filter.alignment_window_s (1 s) before the smoother can start.
constexpr double kAlignmentWindow_s = 1.0;

RunFolder RunOnce(const std::string& dataset_dir, bool smoother, TeleopOutcome* outcome) {
  TeleopOptions o;
  o.dataset_dir = dataset_dir;
  o.config_file = kConfig;
  o.smoother = smoother;
  o.loop.progress_every_frames = 0;
  return RunTeleop(o, nullptr, {}, outcome);
}

TEST(TeleopSmoother, LeavesTheFilterUntouchedAndReportsEveryKeyframe) {
  test::ScopedTempDir dir("teleop_smoother");
  const std::string data =
      test::SimulateInto(test::ShortPaperRobot(kDuration_s), dir.Join("data"));
  TeleopOutcome without_outcome, with_outcome;
  const RunFolder without = RunOnce(data, false, &without_outcome);
  const RunFolder with = RunOnce(data, true, &with_outcome);

  // Bit for bit the same poses: the smoother only reads what the filter produced.
  ASSERT_EQ(with.trajectory.size(), without.trajectory.size());
  for (size_t i = 0; i < with.trajectory.size(); ++i) {
    ASSERT_EQ(with.trajectory[i].t_ns, without.trajectory[i].t_ns);
    ASSERT_EQ(with.trajectory[i].p_RB, without.trajectory[i].p_RB) << "frame " << i;
    ASSERT_EQ(with.trajectory[i].q_RB.coeffs(), without.trajectory[i].q_RB.coeffs()) << "frame " << i;
  }
  EXPECT_FALSE(without.consistency.has_value());

  ASSERT_TRUE(with.smoother_updates.has_value());
  ASSERT_TRUE(with.consistency.has_value());
  const double smoothed_s = kDuration_s - kAlignmentWindow_s;
  EXPECT_GE(static_cast<double>(with.smoother_updates->size()),
            kMinKeyframesPerSecond * smoothed_s - 1.0);
  std::set<std::int64_t> frames;
  for (const auto& u : *with.smoother_updates) {
    EXPECT_TRUE(frames.insert(u.frame).second) << "frame " << u.frame << " solved twice";
    EXPECT_GT(u.solve.iterations, 0);
  }
  const AppConfig config = LoadAppConfig(kConfig);
  // Every keyframe but the last window's is settled and judged.
  EXPECT_EQ(with.consistency->size() + config.smoother.window_keyframes,
            with.smoother_updates->size());
  for (const auto& r : *with.consistency) {
    EXPECT_GT(r.nees.dof, 0);
    EXPECT_TRUE(std::isfinite(r.nees.statistic));
  }
  // Whatever the verdicts, the commands obey the policy for the health they were sent under.
  EXPECT_TRUE(robot::CheckCommands(with.commands, config.robot).empty());
  EXPECT_EQ(with_outcome.frames, without_outcome.frames);
}

}  // namespace
}  // namespace mimic::tools::teleop
