// The accelerometer bias state, paired: the same run with and without it, on a scene whose
// simulated bias matters. paper_rapid (standing at the origin facing the screen, the shake over
// 1.33-2.0 s, standing again from 2.0 s), rendered by the simulator to 3.5 s with an
// accelerometer bias of b^S = (0.3, -0.3, 0.3) m/s² (|b| = 0.52 m/s², 53 mg: the zero-g offset
// of an uncalibrated consumer MEMS accelerometer; paper_rapid's own 0.07 m/s² would drift only
// 0.035 m here, inside the noise) and the lens covered over [2.5, 3.5) s: those 30 frames are
// replaced by a uniform dark image, as by a hand, so no feature can match and the position rests
// on the accelerometer alone for T = 1 s. The bias had 2.5 s, the shake included, to converge.
//
// The bug class this test must catch: the accelerometer bias not modelled, or modelled but not
// reaching the prediction (the mutation accel-bias-dropped, tests/mutation/mutations.tsv).
// Whoever ignores a bias b takes it for acceleration: over T without vision the position drifts
// by 0.5 |b| T² = 0.26 m (plus the velocity error that the vision-bias conflict leaves at the
// cover's start). With the bias in the state, what remains over T = 1 s is the noise:
//   - accelerometer white noise, 0.02 m/s²/√Hz: σ_n T^1.5 / √3 = 0.012 m per axis, 0.02 m in 3-D;
//   - a tilt error δθ turns g into horizontal acceleration g δθ: if the filter's tilt were off by
//     a whole reading's 0.25 deg (orientation sensor, Table I), 0.043 m/s², 0.5 g δθ T² = 0.021 m;
//   - the error at the cover's start (the standing interface's vision error before the shake,
//     0.01-0.02 m) and its velocity error times T (vision's velocity at 30 Hz, 0.01 m/s: 0.01 m).
// Summed, 0.07 m. The bounds: the modelled run's worst frame under the cover at most half the
// unmodelled drift, 0.13 m (a margin of 2 over the budget), and the run without the bias state
// worse by at least that much. Both fail with the bias dropped from the prediction: that run is
// the unmodelled one. Nothing here depends on how images are matched or gated (there are none
// under the cover), only on the pose at its start.
// Measured 2026-12-22 (seed 1): modelled 0.060 m, unmodelled 0.339 m; with accel-bias-dropped
// planted the modelled run is 0.356 m (the pair's gap -0.017 m), with accel-frame-transposed
// 9.4 m (docs/testing.md).

#include <glog/logging.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/dataset.h"
#include "tests/backend/estimator_run.h"
#include "tests/test_data.h"
#include "tools/common/app_config.h"
#include "tools/simulate/scenario.h"
#include "tools/simulate/simulation.h"

namespace mimic {
namespace {

constexpr char kScenario[] = "configs/scenarios/paper_rapid.yaml";
constexpr char kConfig[] = "configs/paper.yaml";
constexpr double kDuration_s = 3.49;                        // the last frame is the cover's last
constexpr core::Timestamp_ns kCoverStart_ns = 2500000000;   // frame 75, standing since 2.0 s
constexpr core::Timestamp_ns kCoverEnd_ns = 3500000000;     // T = 1 s
constexpr double kCover_s = 1.0;
constexpr int kCoveredFrames = 30;                          // at 30 Hz
constexpr double kCoverGrey = 20.0;                         // a hand over the lens: dark, flat
constexpr int kMinMeasuredBeforeCover = 4;  // features in the last frame before it (clean: 10)
Eigen::Vector3d AccelBias_S_mps2() { return Eigen::Vector3d(0.3, -0.3, 0.3); }

// 0.5 |b| T²: the drift of an unmodelled bias over the cover.
double UnmodelledDrift_m() { return 0.5 * AccelBias_S_mps2().norm() * kCover_s * kCover_s; }

test::EstimatorRun RunWithBiasState(const core::Dataset& dataset, bool bias_in_state) {
  tools::AppConfig config = tools::LoadAppConfig(kConfig);
  if (!bias_in_state) {
    // b^W fixed at 0 with zero variance: the filter without the bias state.
    config.filter.initial_sigma_bias_mps2 = 0.0;
    config.filter.process.sigma_bias_rate_mps3 = 0.0;
  }
  return test::RunEstimator(dataset, config.filter, config.frontend);
}

TEST(AccelBiasOutage, TheBiasStateHoldsThePoseUnderACoveredLens) {
  tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
  scenario.duration_s = kDuration_s;
  scenario.inertial_unit.imu.initial_accel_bias_S_mps2 = AccelBias_S_mps2();
  test::ScopedTempDir temp("accel_bias_outage");
  tools::simulate::WriteSimulatedDataset(scenario, scenario.seed, temp.Join("data"));
  const core::Dataset dataset = core::LoadDataset(temp.Join("data"));
  int covered = 0;
  for (const core::CameraFrameRef& f : dataset.frames) {
    if (f.t_ns < kCoverStart_ns || f.t_ns >= kCoverEnd_ns) continue;
    ASSERT_TRUE(cv::imwrite(f.path, cv::Mat(dataset.image_size(), CV_8UC1, cv::Scalar(kCoverGrey))));
    ++covered;
  }
  ASSERT_EQ(covered, kCoveredFrames);

  const test::EstimatorRun modelled = RunWithBiasState(dataset, true);
  const test::EstimatorRun unmodelled = RunWithBiasState(dataset, false);
  // The filter tracks when the lens is covered (a start never verified would report the
  // assumed pose, the origin, where this user stands), and nothing is measured under it.
  int measured_before = 0;
  for (const test::FrameError& f : modelled.frames) {
    ASSERT_TRUE(f.healthy) << "frame at " << f.t_ns << " ns";
    if (f.t_ns < kCoverStart_ns) measured_before = f.features_measured;
    if (f.t_ns >= kCoverStart_ns && f.t_ns < kCoverEnd_ns) {
      EXPECT_EQ(f.features_measured, 0) << "frame at " << f.t_ns << " ns";
    }
  }
  EXPECT_GE(measured_before, kMinMeasuredBeforeCover);
  const double modelled_m = modelled.MaxPositionError_m(kCoverStart_ns, kCoverEnd_ns - 1);
  const double unmodelled_m = unmodelled.MaxPositionError_m(kCoverStart_ns, kCoverEnd_ns - 1);
  const double bound_m = 0.5 * UnmodelledDrift_m();
  LOG(INFO) << "under the cover: worst frame with the bias state " << modelled_m
            << " m, without " << unmodelled_m << " m; 0.5 |b| T^2 = " << UnmodelledDrift_m() << " m";
  EXPECT_LE(modelled_m, bound_m);
  EXPECT_GE(unmodelled_m - modelled_m, bound_m);
}

}  // namespace
}  // namespace mimic
