// paper_rapid (the paper's Sec. IV.B, Fig. 7): the user shakes the interface at up to 9 rad/s
// between frames 40 and 60, which blurs the images. With the inertial sensors the filter must
// carry the pose through the shake (issue: at most 0.05 m and 2 degrees) and keep tracking
// after it; without them (--no-inertial) it fails, as the paper's vision-only run did.
//
// The bug classes these runs must catch: with the inertial sensors, a filter that does not
// carry the pose through 0.67 s without usable images (a wrong motion model or inertial
// measurement model) exceeds 0.05 m and 2 degrees; without them, vision that is broken
// everywhere (not only in the shake) is caught by the bound before the shake, which vision
// alone must meet as well as the inertial run does, and a shake that no longer defeats vision
// by the 0.2 m floor after it. Together: tracking is lost only after the shake, not before.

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
// Vision alone loses the pose in the shake (measured: 2.8 m, 85 deg rmse); anything under
// these would mean the test no longer shows the paper's Fig. 7 failure.
constexpr double kVisionOnlyMinError_m = 0.2;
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
  // Before the shake vision alone tracks as well as the bound ...
  EXPECT_LE(run.MaxPositionError_m(0, kShakeStart_ns - 1), kMaxPositionError_m);
  // ... through and after it, it does not.
  const double after_m = run.MaxPositionError_m(kShakeStart_ns, end_ns);
  const double after_deg = run.MaxOrientationError_rad(kShakeStart_ns, end_ns) * kDegreesPerRadian;
  LOG(INFO) << "vision only: from the shake on, max " << after_m << " m, " << after_deg << " deg";
  EXPECT_GT(after_m, kVisionOnlyMinError_m);
}

}  // namespace
}  // namespace mimic
