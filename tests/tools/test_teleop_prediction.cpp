// Command at send time (issue 19, item 3; docs/teleop.md "Command at send time"):
// Estimator::PredictPose carries the filter's pose from a frame to a later moment with the
// motion model and the inertial samples received since the frame. Against the simulated truth:
// 100 ms after each frame (a camera 100 ms late) the predicted pose is closer to the true pose
// at that moment than the frame's own pose is; the prediction leaves the filter untouched; a
// prediction to the state's own time without samples is the state's pose.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "backend/estimator.h"
#include "core/camera.h"
#include "core/dataset.h"
#include "core/sensor_stream.h"
#include "tests/test_data.h"
#include "tests/tools/teleop_test_datasets.h"
#include "robot/clock.h"
#include "tools/common/app_config.h"
#include "tools/teleop/paced_source.h"

namespace mimic::tools::teleop {
namespace {

constexpr char kConfig[] = "configs/paper.yaml";
// paper_robot's start: the user stands, then walks backward and looks around (about 0.2 m/s).
constexpr double kDuration_s = 8.0;
// The camera's latency the prediction bridges.
constexpr core::Timestamp_ns kHorizon_ns = 100000000;  // 100 ms
// Frames scored: after the verified start (1 s of probation) and once the filter has settled.
constexpr core::Timestamp_ns kScoreFrom_ns = 3000000000;  // 3 s after the first frame

double AngleBetween_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

class TeleopPrediction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScopedTempDir("teleop_prediction");
    tools::simulate::Scenario scenario = test::ShortPaperRobot(kDuration_s);
    scenario.render.samples_per_pixel = 1;
    dataset_ = new core::Dataset(core::LoadDataset(test::SimulateInto(scenario, dir_->Join("data"))));
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete dir_;
  }
  static test::ScopedTempDir* dir_;
  static core::Dataset* dataset_;
};
test::ScopedTempDir* TeleopPrediction::dir_ = nullptr;
core::Dataset* TeleopPrediction::dataset_ = nullptr;

// All samples of the dataset in the estimator's order.
std::vector<core::SensorSample> AllSamples(const core::Dataset& dataset) {
  core::SensorStream stream = core::SensorStream::FromDataset(dataset);
  std::vector<core::SensorSample> samples;
  core::SensorSample s;
  while (stream.Next(&s)) samples.push_back(s);
  return samples;
}

TEST_F(TeleopPrediction, ThePosePredictedToTheSendMomentIsCloserToTheTruthThanTheFramesPose) {
  const AppConfig app = LoadAppConfig(kConfig);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(dataset_->camera);
  backend::Estimator estimator(app.filter, app.frontend, *camera, app.filter.q_IS);
  const std::vector<core::SensorSample> samples = AllSamples(*dataset_);
  ASSERT_FALSE(samples.empty());
  const core::Timestamp_ns t0_ns = core::TimestampOf(samples.front());

  double frame_position_m2 = 0.0, predicted_position_m2 = 0.0;
  double frame_angle_rad2 = 0.0, predicted_angle_rad2 = 0.0;
  int scored = 0, applied = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::optional<backend::FrameResult> result = estimator.AddSample(samples[i]);
    if (!result || !result->bootstrapped || result->t_ns - t0_ns < kScoreFrom_ns) continue;
    const core::Timestamp_ns send_ns = result->t_ns + kHorizon_ns;
    if (send_ns > dataset_->ground_truth.back().pose.t_ns) break;
    // What a camera 100 ms late leaves received by the send moment: the inertial and
    // orientation samples after the frame, up to then.
    std::vector<core::SensorSample> ahead;
    for (std::size_t j = i + 1; j < samples.size() && core::TimestampOf(samples[j]) <= send_ns; ++j) {
      if (!std::holds_alternative<core::CameraFrame>(samples[j])) ahead.push_back(samples[j]);
    }
    const std::optional<backend::PredictedPose> predicted = estimator.PredictPose(ahead, send_ns);
    ASSERT_TRUE(predicted.has_value()) << "frame at " << result->t_ns;
    EXPECT_EQ(predicted->t_ns, send_ns);
    applied += predicted->samples_applied;
    const core::StampedPose truth = test::GroundTruthPoseAt(*dataset_, send_ns);
    frame_position_m2 += (result->p_WI_m - truth.p_RB).squaredNorm();
    predicted_position_m2 += (predicted->p_WI_m - truth.p_RB).squaredNorm();
    frame_angle_rad2 += std::pow(AngleBetween_rad(result->q_WI, truth.q_RB), 2);
    predicted_angle_rad2 += std::pow(AngleBetween_rad(predicted->q_WI, truth.q_RB), 2);
    ++scored;
  }
  ASSERT_GT(scored, 100);
  const double frame_rms_m = std::sqrt(frame_position_m2 / scored);
  const double predicted_rms_m = std::sqrt(predicted_position_m2 / scored);
  const double frame_rms_deg = std::sqrt(frame_angle_rad2 / scored) * 180.0 / M_PI;
  const double predicted_rms_deg = std::sqrt(predicted_angle_rad2 / scored) * 180.0 / M_PI;
  std::cout << scored << " frames, against the truth 100 ms later: the frame's pose " << frame_rms_m
            << " m, " << frame_rms_deg << " deg rms; predicted " << predicted_rms_m << " m, "
            << predicted_rms_deg << " deg rms (" << applied << " inertial/orientation updates)\n";
  EXPECT_GT(applied, scored) << "the samples received since the frame were used";
  EXPECT_LT(predicted_rms_m, frame_rms_m);
  EXPECT_LT(predicted_rms_deg, frame_rms_deg);
}

// The prediction works on a copy: a filter asked for predictions every frame estimates exactly
// as one that is not; and to the state's own time without samples it is the state's pose.
TEST_F(TeleopPrediction, PredictingLeavesTheFilterAsItWasAndPredictsNothingForNoTime) {
  const AppConfig app = LoadAppConfig(kConfig);
  const std::unique_ptr<core::CameraModel> camera = core::MakeCamera(dataset_->camera);
  backend::Estimator asked(app.filter, app.frontend, *camera, app.filter.q_IS);
  backend::Estimator left(app.filter, app.frontend, *camera, app.filter.q_IS);
  EXPECT_FALSE(asked.PredictPose({}, 0).has_value()) << "no state before the bootstrap";
  const std::vector<core::SensorSample> samples = AllSamples(*dataset_);
  int compared = 0;
  for (std::size_t i = 0; i < samples.size() && compared < 200; ++i) {
    const std::optional<backend::FrameResult> a = asked.AddSample(samples[i]);
    const std::optional<backend::FrameResult> b = left.AddSample(samples[i]);
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a || !a->bootstrapped) continue;
    const std::optional<backend::PredictedPose> now = asked.PredictPose({}, a->t_ns);
    ASSERT_TRUE(now.has_value());
    EXPECT_NEAR((now->p_WI_m - a->p_WI_m).norm(), 0.0, 1e-12);
    EXPECT_NEAR(AngleBetween_rad(now->q_WI, a->q_WI), 0.0, 1e-9);
    std::vector<core::SensorSample> ahead(samples.begin() + i + 1,
                                          samples.begin() + std::min(samples.size(), i + 20));
    ASSERT_TRUE(asked.PredictPose(ahead, a->t_ns + kHorizon_ns).has_value());
    EXPECT_FALSE(asked.PredictPose({}, a->t_ns - 1).has_value()) << "not into the past";
    EXPECT_EQ(a->p_WI_m, b->p_WI_m);
    EXPECT_EQ(a->q_WI.coeffs(), b->q_WI.coeffs());
    ++compared;
  }
  EXPECT_EQ(compared, 200);
}

// Samples from a list, in its order.
class ListSource final : public core::SensorSource {
 public:
  explicit ListSource(std::vector<core::SensorSample> samples) : samples_(std::move(samples)) {}
  bool Next(core::SensorSample* out) override {
    if (next_ >= samples_.size()) return false;
    *out = samples_[next_++];
    return true;
  }

 private:
  std::vector<core::SensorSample> samples_;
  std::size_t next_ = 0;
};

core::InertialSample InertialAt(core::Timestamp_ns t_ns) {
  core::InertialSample s;
  s.t_ns = t_ns;
  return s;
}

// A paced replay with a camera delay: a frame is not released before its stamp plus the delay
// (only lower bounds are asserted: the machine may be slow); the inertial samples behind it
// wait, but count as received once due, and ReceivedAhead hands them out in time order.
TEST(PacedSource, ACameraDelayHoldsTheFrameAndTheSamplesBehindItCountAsReceived) {
  constexpr core::Timestamp_ns kMs = 1000000;
  core::CameraFrame frame;
  frame.t_ns = 10 * kMs;
  core::CameraFrame next_frame;
  next_frame.t_ns = 35 * kMs;  // due at 85 ms: read ahead, not received, and not in the way
  ListSource list({InertialAt(0), frame, InertialAt(20 * kMs), InertialAt(30 * kMs), next_frame,
                   InertialAt(40 * kMs), InertialAt(50 * kMs)});
  PacingOptions pacing;
  pacing.camera_delay_s = 0.05;
  PacedSource paced(&list, nullptr, pacing);
  core::SensorSample s;
  ASSERT_TRUE(paced.Next(&s));
  const core::Timestamp_ns start_ns = robot::SteadyNow_ns();
  ASSERT_TRUE(paced.Next(&s));
  ASSERT_TRUE(std::holds_alternative<core::CameraFrame>(s));
  EXPECT_GE(robot::SteadyNow_ns() - start_ns, 55 * kMs) << "10 ms stamp + 50 ms delay, less the first's 5 ms margin";
  EXPECT_GE(paced.SensorNow(robot::SteadyNow_ns()), 60 * kMs);
  std::vector<core::SensorSample> ahead;
  paced.ReceivedAhead(10 * kMs, 45 * kMs, &ahead);
  ASSERT_EQ(ahead.size(), 3u) << "20, 30 and 40 ms (behind the next frame); 50 ms is past the horizon";
  EXPECT_EQ(core::TimestampOf(ahead[0]), 20 * kMs);
  EXPECT_EQ(core::TimestampOf(ahead[1]), 30 * kMs);
  EXPECT_EQ(core::TimestampOf(ahead[2]), 40 * kMs);
  for (core::Timestamp_ns t : {20 * kMs, 30 * kMs, 35 * kMs, 40 * kMs, 50 * kMs}) {
    ASSERT_TRUE(paced.Next(&s));
    EXPECT_EQ(core::TimestampOf(s), t);
  }
  EXPECT_FALSE(paced.Next(&s));
}

}  // namespace
}  // namespace mimic::tools::teleop
