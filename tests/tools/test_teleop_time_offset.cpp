// The camera-inertial time offset estimated online (issue 19; docs/filter.md "Time offset"):
// faults_camera_late_40ms stamps every frame 40 ms after its exposure and says nothing of it;
// with configs/time_offset.yaml the filter's t̂_d must reach the truth, t_d = −40 ms, within
// the error its own σ admits, and σ must have learned from the motion. The truth is the
// scenario's fault, not an earlier run's output.
//
// Measured (Release, this test's 1-sample rendering, seed 1): t̂_d −35.1 ± 3.5 ms at 10 s,
// −37.9 ± 1.9 ms at the end (with the rotation from the state's ω̂ instead of the gyro's,
// `rotation_from_gyro: false`, it is −22.1 ± 3.6 and −31.1 ± 2.2 ms: 5.0 and 4.0 σ off, and
// the test fails). scripts/time_offset.sh
// gives the 5-seed figures at 4 samples per pixel.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kScenario[] = "configs/scenarios/faults_camera_late_40ms.yaml";
constexpr char kConfig[] = "configs/time_offset.yaml";
constexpr double kRun_s = 15.0;
// By 10 s the walk has turned left and right (docs/filter.md: 3.9 ms median error at 10 s over
// seeds 1-5, σ 3.2-3.6 ms); a consistent estimate is within 3σ of the truth there and at the
// end, and far better than its prior (0 ± 50 ms, so 40 ms off).
constexpr double kCheck_s = 10.0;
constexpr double kMaxSigmas = 3.0;
constexpr double kMaxSigmaAtEnd_s = 0.004;
constexpr double kMaxErrorAtEnd_s = 0.006;

TEST(TeleopTimeOffset, TheEstimateReachesTheCamerasUnrecordedLatencyWithinItsSigma) {
  test::ScopedTempDir dir("teleop_time_offset");
  const test::ScenarioRun r = test::RunScenarioStart(kScenario, kRun_s, kConfig, dir.Join("data"));
  const double truth_s = -r.scenario.faults.camera_stamp_offset_s;
  ASSERT_LT(truth_s, 0.0) << "the scenario no longer stamps its frames late";
  ASSERT_TRUE(r.run.time_offset.has_value()) << "no time_offset.csv in the run folder";
  const std::vector<TimeOffsetRow>& rows = *r.run.time_offset;
  ASSERT_FALSE(rows.empty());
  const core::Timestamp_ns t0_ns = rows.front().t_ns;
  const TimeOffsetRow* at_check = nullptr;
  for (const TimeOffsetRow& row : rows) {
    if (core::NanosecondsToSeconds(row.t_ns - t0_ns) <= kCheck_s) at_check = &row;
  }
  ASSERT_NE(at_check, nullptr);
  const TimeOffsetRow& end = rows.back();
  std::printf("t_d at %.0f s: %.1f +- %.1f ms; at the end: %.1f +- %.1f ms; truth %.1f ms\n", kCheck_s,
              1e3 * at_check->t_d_s, 1e3 * at_check->sigma_s, 1e3 * end.t_d_s, 1e3 * end.sigma_s,
              1e3 * truth_s);
  EXPECT_LT(std::abs(at_check->t_d_s - truth_s), kMaxSigmas * at_check->sigma_s);
  EXPECT_LT(std::abs(end.t_d_s - truth_s), kMaxSigmas * end.sigma_s);
  EXPECT_LT(std::abs(end.t_d_s - truth_s), kMaxErrorAtEnd_s);
  EXPECT_LT(end.sigma_s, kMaxSigmaAtEnd_s);
  EXPECT_NEAR(test::SummaryNumber(r.run, "time_offset_s"), end.t_d_s, 1e-12);
}

}  // namespace
}  // namespace mimic::tools::teleop
