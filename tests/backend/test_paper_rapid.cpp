// paper_rapid (the paper's Sec. IV.B, Fig. 7): the user shakes the interface at up to 9 rad/s
// between frames 40 and 60, which blurs the images. With the inertial sensors the filter must
// carry the pose through the shake (issue: at most 0.05 m and 2 degrees) and keep tracking
// after it; without them (--no-inertial) it fails, as the paper's vision-only run did.
//
// The bug classes these runs must catch (each planted by scripts/mutation.sh, figures in
// docs/testing.md):
//   - With the inertial sensors: an inertial measurement model that is right at rest but wrong
//     once the interface turns (accel-frame-transposed: the specific force rotated by R^SW
//     instead of R^WS). At rest facing the screen R^WS = I and nothing shows; in the shake the
//     interface turns by +-20 deg, so g and the shake's accelerations are rotated by up to 40
//     deg the wrong way, metres per second squared of false acceleration while the blurred
//     images hold little: far past the 0.05 m and 2 deg. The bounds are the issue's
//     acceptance; the clean run's 0.04 m there is the inertial drift the noise leaves.
//   - Without them: vision broken everywhere (innovation-sign, image-position-jacobian-sign),
//     caught before the shake, where vision alone must hold the pose to what the pixel noise
//     allows (kVisionOnlyMaxBeforeShake_m below); and a shake that no longer defeats vision,
//     or a loss that comes before the shake or only long after it: the first frame lost lies
//     inside the shake. Together: tracking is lost in the shake, not before.
// The accelerometer bias is tested with and without its state in test_accel_bias_outage.cpp:
// this scene's bias (0.07 m/s²) is too small to show over the shake.

#include <glog/logging.h>
#include <gtest/gtest.h>

#include <cmath>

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
constexpr double kMaxPositionError_m = 0.05;  // the bound through the shake
constexpr double kMaxOrientationError_deg = 2.0;
constexpr core::Timestamp_ns kShakeStart_ns = 1333333333;  // frame 40
constexpr core::Timestamp_ns kShakeEnd_ns = 2000000000;    // frame 60
constexpr core::Timestamp_ns kSettled_ns = 2333333333;     // 10 frames after the shake
constexpr double kMinMeasuredAfterShake = 4.0;  // mean features measured per frame after it
// Vision alone before the shake, standing 2 m from the screen: a frame's pose from the four
// known corners alone, with the matching error of these renderings (0.35 px rms per axis,
// test_pipeline_consistency.cpp), is off laterally by Z σ / f = 2 m · 0.35 / 195 = 3.6 mm per
// corner, times Z / (w/2) = 3.3 for the lateral-yaw ambiguity of a 1.22 m target, over √4
// corners: 6 mm; in depth by Z² σ / (f r) / √4 = 4.7 mm (r = 0.76 m, the corners' distance
// from the centre). Three times the 3-D single-frame error, 0.025 m; the mapped features and
// the filter's averaging over the 40 standing frames only make it smaller (clean: 0.0024 m).
constexpr double kVisionOnlyMaxBeforeShake_m = 0.025;
// Lost: 0.2 m at the screen's 2 m is 0.1 rad of view, 20 px at f = 195 px, beyond any search
// region the filter opens (3 σ of its 1 px noise plus the pose's own uncertainty): features
// are no longer found where predicted. Vision alone gets there in the shake (clean: first at
// 1.57 s, 7.3 m worst afterwards).
constexpr double kVisionOnlyLost_m = 0.2;
constexpr double kDegreesPerRadian = 180.0 / M_PI;

class PaperRapid : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new test::ScopedTempDir("paper_rapid");
    const tools::simulate::Scenario scenario = tools::simulate::LoadScenario(kScenario);
    tools::simulate::WriteSimulatedDataset(scenario, scenario.seed, temp_->Join("data"));
    dataset_ = new core::Dataset(core::LoadDataset(temp_->Join("data")));
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete temp_;
  }
  static test::ScopedTempDir* temp_;
  static core::Dataset* dataset_;
};
test::ScopedTempDir* PaperRapid::temp_ = nullptr;
core::Dataset* PaperRapid::dataset_ = nullptr;

TEST_F(PaperRapid, InertialSensorsCarryThePoseThroughTheShake) {
  const tools::AppConfig config = tools::LoadAppConfig(kConfig);
  const test::EstimatorRun run = test::RunEstimator(*dataset_, config.filter, config.frontend);
  ASSERT_EQ(run.frames.size(), dataset_->frames.size());
  const core::Timestamp_ns end_ns = dataset_->frames.back().t_ns;
  const double shake_m = run.MaxPositionError_m(kShakeStart_ns, kShakeEnd_ns);
  const double shake_deg = run.MaxOrientationError_rad(kShakeStart_ns, kShakeEnd_ns) * kDegreesPerRadian;
  const double all_m = run.MaxPositionError_m(0, end_ns);
  const double all_deg = run.MaxOrientationError_rad(0, end_ns) * kDegreesPerRadian;
  LOG(INFO) << "with inertial: shake max " << shake_m << " m, " << shake_deg << " deg; whole run max "
            << all_m << " m, " << all_deg << " deg";
  EXPECT_LE(all_m, kMaxPositionError_m);
  EXPECT_LE(all_deg, kMaxOrientationError_deg);
  // Tracking continues: features are measured again once the shake is over.
  double measured = 0.0;
  int frames = 0;
  for (const test::FrameError& f : run.frames) {
    EXPECT_TRUE(f.healthy) << "frame at " << f.t_ns << " ns";
    if (f.t_ns < kSettled_ns) continue;
    measured += f.features_measured;
    ++frames;
  }
  ASSERT_GT(frames, 0);
  EXPECT_GE(measured / frames, kMinMeasuredAfterShake);
  EXPECT_EQ(run.rejected_updates, 0);
}

TEST_F(PaperRapid, VisionAloneFailsInTheShakeAsInThePapersFigure7) {
  tools::AppConfig config = tools::LoadAppConfig(kConfig);
  config.filter.sensors.use_orientation = false;
  config.filter.sensors.use_accelerometer = false;
  config.filter.sensors.use_gyroscope = false;
  const test::EstimatorRun run = test::RunEstimator(*dataset_, config.filter, config.frontend);
  const core::Timestamp_ns end_ns = dataset_->frames.back().t_ns;
  // Before the shake vision alone tracks to its pixel noise ...
  const double before_m = run.MaxPositionError_m(0, kShakeStart_ns - 1);
  EXPECT_LE(before_m, kVisionOnlyMaxBeforeShake_m);
  // ... and loses the pose in the shake: the first frame off by more than kVisionOnlyLost_m
  // lies inside it.
  core::Timestamp_ns lost_ns = -1;
  for (const test::FrameError& f : run.frames) {
    if (f.position_error_m > kVisionOnlyLost_m) {
      lost_ns = f.t_ns;
      break;
    }
  }
  const double after_m = run.MaxPositionError_m(kShakeStart_ns, end_ns);
  const double after_deg = run.MaxOrientationError_rad(kShakeStart_ns, end_ns) * kDegreesPerRadian;
  LOG(INFO) << "vision only: before the shake max " << before_m << " m; lost (over "
            << kVisionOnlyLost_m << " m) first at " << lost_ns << " ns; from the shake on, max "
            << after_m << " m, " << after_deg << " deg";
  EXPECT_GE(lost_ns, kShakeStart_ns) << "lost before the shake, or never";
  EXPECT_LE(lost_ns, kShakeEnd_ns) << "not lost in the shake";
}

}  // namespace
}  // namespace mimic
