// mimic_teleop --smoother: the smoother runs beside the filter without touching it. The
// filter's poses with the smoother on are the very poses without it (the real-time path is
// untouched), the smoother keeps up with one window solve per keyframe at 5 or more keyframes
// per second of data, and its monitor's verdicts reach the run folder and the robot policy.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "robot/command_check.h"
#include "tests/backend/calibration_truth.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "tools/common/app_config.h"
#include "tools/simulate/scenario.h"
#include "tools/teleop/pipeline.h"
#include "tools/teleop/run_output.h"
#include "tools/teleop/run_summary.h"
#include "tools/teleop/teleop_config.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kDuration_s = 6.0;
// The keyframe rule takes one at the latest every smoother.keyframes.max_interval_s (0.15 s).
constexpr double kMinKeyframesPerSecond = 5.0;

RunFolder RunOnce(const std::string& dataset_dir, bool smoother, TeleopOutcome* outcome,
                  const std::string& config_file = kConfig) {
  TeleopOptions o;
  o.dataset_dir = dataset_dir;
  o.config_file = config_file;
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
  // From the bootstrap frame on: the keyframes taken while the filter settles R^WO
  // (filter.alignment_window_s) wait for it and are solved then.
  EXPECT_GE(static_cast<double>(with.smoother_updates->size()),
            kMinKeyframesPerSecond * kDuration_s - 1.0);
  EXPECT_EQ(with.smoother_updates->front().frame, 0);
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
    // At the bootstrap frame the filter's pose is exact (P = 0, configs/paper.yaml's
    // initial_sigma_*): no NEES there; every later keyframe has one.
    if (r.frame == 0) {
      EXPECT_EQ(r.nees.dof, 0);
    } else {
      EXPECT_GT(r.nees.dof, 0) << "keyframe " << r.frame;
    }
    EXPECT_TRUE(std::isfinite(r.nees.statistic));
  }
  // Whatever the verdicts, the commands obey the policy for the health they were sent under.
  EXPECT_TRUE(robot::CheckCommands(with.commands, config.robot).empty());
  EXPECT_EQ(with_outcome.frames, without_outcome.frames);
}

// --no-inertial switches every inertial sensor off for the filter and the smoother together:
// the resolved config's smoother has no orientation, accelerometer or gyroscope residual,
// and the window solved over a run of a dataset that has all three sensors holds none of
// them (with the sensors on, the same run's windows hold all three kinds: the check can fail).
TEST(TeleopSmoother, NoInertialLeavesTheSmootherWithoutInertialResiduals) {
  test::ScopedTempDir dir("teleop_smoother_no_inertial");
  const std::string data = test::SimulateInto(test::ShortPaperRobot(3.0), dir.Join("data"));
  TeleopOptions o;
  o.dataset_dir = data;
  o.config_file = kConfig;
  o.smoother = true;
  o.loop.progress_every_frames = 0;

  const TeleopConfig with_inertial = ResolveTeleopConfig(o);
  const backend::smoother::ResidualNoise& on = with_inertial.app.smoother.noise;
  ASSERT_TRUE(on.use_orientation && on.use_accelerometer && on.use_gyroscope);
  o.use_inertial = false;
  const TeleopConfig vision_only = ResolveTeleopConfig(o);
  const backend::smoother::ResidualNoise& off = vision_only.app.smoother.noise;
  EXPECT_FALSE(off.use_orientation);
  EXPECT_FALSE(off.use_accelerometer);
  EXPECT_FALSE(off.use_gyroscope);

  const auto counts_over_run = [&](const TeleopOptions& options) {
    TeleopOutcome outcome;
    const RunFolder run = RunTeleop(options, nullptr, {}, &outcome);
    backend::smoother::ResidualCounts total;
    EXPECT_TRUE(run.smoother_updates.has_value());
    for (const auto& u : *run.smoother_updates) {
      total.reprojection += u.solve.residuals.reprojection;
      total.orientation += u.solve.residuals.orientation;
      total.accel += u.solve.residuals.accel;
      total.gyro += u.solve.residuals.gyro;
    }
    return total;
  };
  const backend::smoother::ResidualCounts none = counts_over_run(o);
  EXPECT_GT(none.reprojection, 0);
  EXPECT_EQ(none.orientation, 0);
  EXPECT_EQ(none.accel, 0);
  EXPECT_EQ(none.gyro, 0);
  o.use_inertial = true;
  const backend::smoother::ResidualCounts all = counts_over_run(o);
  EXPECT_GT(all.orientation, 0);
  EXPECT_GT(all.accel, 0);
  EXPECT_GT(all.gyro, 0);
}

// The monitor against the injected faults (issue #7; docs/smoother.md, "Verdicts"), with
// configs/sensor_spec.yaml: the first seconds of faults_clean, faults_mount_3deg and
// faults_focal_5pct (one ray per pixel, so they render quickly). The clean run gets no
// inconsistent report; the 3° mounting error and the 5 % focal error are reported
// inconsistent within 5 s of the start, the focal error by the calibration test.
constexpr char kSensorSpecConfig[] = "configs/sensor_spec.yaml";
constexpr double kFaultRun_s = 8.0;
constexpr double kMaxDetection_s = 5.0;
constexpr double kFocalFault = 1.05;  // faults_focal_5pct: the recorded fu, fv / the true ones
constexpr double kSigmas = 3.0;       // the calibration statistic's range (calibration_truth.h)

RunFolder RunFaultScenario(const std::string& scenario_file, const std::string& dir) {
  simulate::Scenario scenario = simulate::LoadScenario(scenario_file);
  scenario.duration_s = kFaultRun_s;
  scenario.render.samples_per_pixel = 1;
  const std::string data = test::SimulateInto(scenario, dir);
  TeleopOutcome outcome;
  return RunOnce(data, true, &outcome, kSensorSpecConfig);
}

// The first inconsistent report whose reason names `test` (any test when empty).
const backend::smoother::ConsistencyReport* FirstInconsistent(const RunFolder& run,
                                                              const std::string& test = "") {
  for (const auto& r : *run.consistency) {
    if (r.level == backend::smoother::ConsistencyLevel::kInconsistent &&
        r.reason.find(test) != std::string::npos) {
      return &r;
    }
  }
  return nullptr;
}

TEST(TeleopSmoother, SensorSpecMonitorKeepsTheCleanRunAndCatchesBothFaults) {
  test::ScopedTempDir dir("teleop_smoother_faults");
  const RunFolder clean =
      RunFaultScenario("configs/scenarios/faults_clean.yaml", dir.Join("clean"));
  const RunFolder mount =
      RunFaultScenario("configs/scenarios/faults_mount_3deg.yaml", dir.Join("mount"));
  const RunFolder focal =
      RunFaultScenario("configs/scenarios/faults_focal_5pct.yaml", dir.Join("focal"));
  ASSERT_TRUE(clean.consistency.has_value() && mount.consistency.has_value() &&
              focal.consistency.has_value());
  ASSERT_FALSE(clean.consistency->empty());
  for (const auto& r : *clean.consistency) {
    EXPECT_NE(r.level, backend::smoother::ConsistencyLevel::kInconsistent)
        << "clean run, keyframe at " << core::NanosecondsToSeconds(r.t_ns) << " s: " << r.reason;
  }
  const backend::smoother::ConsistencyReport* mount_report = FirstInconsistent(mount);
  ASSERT_NE(mount_report, nullptr) << "the mounting error was never reported";
  EXPECT_LE(core::NanosecondsToSeconds(mount_report->t_ns), kMaxDetection_s);

  // The focal error: the known features' corners lie 3.8 px from where the recorded
  // calibration projects them from the start pose, and the smoother's focal scale, started at
  // the bootstrap frame, moves away from 1 by more than the calibration allows.
  const backend::smoother::ConsistencyReport* focal_report = FirstInconsistent(focal, "calibration");
  ASSERT_NE(focal_report, nullptr) << "the focal error was never reported";
  EXPECT_LE(core::NanosecondsToSeconds(focal_report->t_ns), kMaxDetection_s);
  EXPECT_LT(focal_report->focal_scale, 1.0);  // the recorded f is 5 % too long
  // Not only "inconsistent": at every report with a verdict the statistic is (ŝ − 1)² over the
  // prior variance the window explained, e = σ_s² − P, with σ_s from the config and P the
  // variance reported; and ŝ has moved from 1 toward the truth 1/1.05, but by no more than the
  // data can say (|ŝ − 1| within |K Δ| + 3 sd, tests/backend/calibration_truth.h). In the whole
  // pipeline ŝ − 1 comes out near half of K Δ (the pose and the points absorb part of a focal
  // error), so the truth gives the statistic an upper bound here, the formula its value.
  const double prior_sigma =
      LoadAppConfig(kSensorSpecConfig).smoother.start_prior.sigma_focal_scale;
  int focal_tests = 0;
  for (const auto& r : *focal.consistency) {
    if (r.calibration.dof == 0) continue;
    ++focal_tests;
    const test::CalibrationTruth truth =
        test::CalibrationFromTruth(1.0 / kFocalFault, prior_sigma, r.focal_scale_sigma, kSigmas);
    ASSERT_GT(truth.explained, 0.0);
    const double offset = r.focal_scale - 1.0;
    EXPECT_NEAR(r.calibration.statistic, offset * offset / truth.explained,
                1e-9 * r.calibration.statistic)
        << "keyframe at " << r.t_ns << " ns";
    EXPECT_LT(offset, 0.0) << "keyframe at " << r.t_ns << " ns";
    EXPECT_LE(std::abs(offset), std::abs(truth.expected_offset) + kSigmas * truth.offset_sd)
        << "keyframe at " << r.t_ns << " ns";
    EXPECT_LE(r.calibration.statistic, truth.d2_high) << "keyframe at " << r.t_ns << " ns";
  }
  EXPECT_GT(focal_tests, 0);
  // The verdict reached the robot once its keyframe had settled, after the keyframe itself
  // (when exactly depends on how far the smoother's thread lags in this fast replay).
  EXPECT_GT(test::SummaryNumber(focal, "first_inconsistent_frame_s"),
            test::SummaryNumber(focal, "first_inconsistent_s"));
  EXPECT_EQ(test::SummaryNumber(clean, "first_inconsistent_frame_s"), -1.0);
  int calibration_tests = 0;
  for (const auto& r : *clean.consistency) {
    if (r.calibration.dof == 0) continue;  // no verdict (too little information on s yet)
    ++calibration_tests;
    EXPECT_LT(r.calibration.statistic, r.calibration.doubtful_bound)
        << "clean run, keyframe at " << core::NanosecondsToSeconds(r.t_ns) << " s";
  }
  EXPECT_GT(calibration_tests, 0);
}

// paper_rapid's shake (9 rad/s, ±56 m/s² within 50 ms) is a clean run too: with the motion
// model's noise of configs/sensor_spec.yaml (300 m/s³, 30 rad/s²) the filter follows it and no
// report is inconsistent. With configs/paper.yaml's 100 m/s³ and 9 rad/s² the inertial NIS
// of the same run is far above its bound from the first swing (docs/filter.md,
// "configs/sensor_spec.yaml's motion-model noise").
TEST(TeleopSmoother, SensorSpecMonitorKeepsTheRapidShakeConsistent) {
  test::ScopedTempDir dir("teleop_smoother_rapid");
  simulate::Scenario scenario = simulate::LoadScenario("configs/scenarios/paper_rapid.yaml");
  scenario.render.samples_per_pixel = 1;
  const std::string data = test::SimulateInto(scenario, dir.Join("data"));
  TeleopOutcome outcome;
  const RunFolder run = RunOnce(data, true, &outcome, kSensorSpecConfig);
  ASSERT_TRUE(run.consistency.has_value());
  ASSERT_FALSE(run.consistency->empty());
  constexpr double kShakeStart_s = 1.33, kShakeEnd_s = 2.0;
  bool judged_the_shake = false;
  for (const auto& r : *run.consistency) {
    const double t_s = core::NanosecondsToSeconds(r.t_ns);
    EXPECT_NE(r.level, backend::smoother::ConsistencyLevel::kInconsistent)
        << "keyframe at " << t_s << " s: " << r.reason << ", inertial NIS "
        << r.nis_inertial.statistic << " / " << r.nis_inertial.dof;
    judged_the_shake |= t_s >= kShakeStart_s && t_s <= kShakeEnd_s;
  }
  EXPECT_TRUE(judged_the_shake) << "no settled keyframe inside the shake";
}

}  // namespace
}  // namespace mimic::tools::teleop
