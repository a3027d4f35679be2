// mimic_imu_send's logic (tools/imu_send/imu_send.h) against the live sources: a dataset sent
// as live streams (its frames as a lossless video through the camera source, its inertial
// samples over UDP on 127.0.0.1, timestamps kept) comes out of LiveSensorSource as exactly the
// sample sequence SensorStream replays, so the estimator sees the same input.

#include "tools/imu_send/imu_send.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "core/dataset_writer.h"
#include "core/sensor_stream.h"
#include "tests/test_data.h"
#include "tools/teleop/inertial_line_source.h"
#include "tools/teleop/live_camera_source.h"
#include "tools/teleop/live_source.h"

namespace mimic::tools::imu_send {
namespace {

constexpr double kMaxWait_s = 3.0;
constexpr int kWidth = 64;
constexpr int kHeight = 48;

core::Dataset SmallDataset(const std::string& dir) {
  core::DatasetWriter writer(dir);
  core::CameraCalibration camera;
  camera.width_px = kWidth;
  camera.height_px = kHeight;
  camera.fu_px = camera.fv_px = 50.0;
  camera.cu_px = kWidth / 2.0;
  camera.cv_px = kHeight / 2.0;
  camera.rate_hz = 30.0;
  writer.SetCameraCalibration(camera);
  writer.SetInertialCalibration(core::InertialCalibration());
  writer.SetOrientationCalibration(core::OrientationCalibration());
  cv::RNG rng(3);
  for (int i = 0; i < 10; ++i) {
    cv::Mat image(kHeight, kWidth, CV_8UC1);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    writer.AddCameraFrame(core::SecondsToNanoseconds(i / 30.0), image);
  }
  for (int i = 0; i < 70; ++i) {  // 200 Hz, the same instants as some frames and readings
    core::InertialSample s;
    s.t_ns = core::SecondsToNanoseconds(i / 200.0);
    s.w_S_radps = Eigen::Vector3d(rng.gaussian(0.1), rng.gaussian(0.1), rng.gaussian(0.1));
    s.f_S_mps2 = Eigen::Vector3d(rng.gaussian(0.1), 9.81 + rng.gaussian(0.1), rng.gaussian(0.1));
    writer.AddInertial(s);
  }
  for (int i = 0; i < 10; ++i) {
    core::OrientationSample s;
    s.t_ns = core::SecondsToNanoseconds(i / 30.0);
    s.q_OS = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d(0.3, 1.0, 0.1).normalized()));
    writer.AddOrientation(s);
  }
  writer.Finish();
  return core::LoadDataset(dir);
}

TEST(ImuSend, DatasetLinesAreInStreamOrder) {
  test::ScopedTempDir dir("imu_send_lines");
  const core::Dataset dataset = SmallDataset(dir.path());
  const std::vector<TimedLine> lines = DatasetLines(dataset);
  ASSERT_EQ(lines.size(), dataset.inertial.size() + dataset.orientation.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    ASSERT_LE(lines[i - 1].t_ns, lines[i].t_ns);
    if (lines[i - 1].t_ns == lines[i].t_ns) {
      EXPECT_EQ(lines[i - 1].text.rfind("imu,", 0), 0u);
    }
  }
}

TEST(ImuSend, LiveStreamsReproduceTheReplayedSequence) {
  test::ScopedTempDir dir("imu_send_live");
  const core::Dataset dataset = SmallDataset(dir.Join("dataset"));
  const std::string video = dir.Join("frames.avi");
  ASSERT_EQ(WriteDatasetVideo(dataset, video), 10);
  EXPECT_TRUE(std::filesystem::exists(dir.Join("frames.timestamps.csv")));

  LiveCameraOptions camera;
  camera.source = video;
  camera.timestamps = LiveTimestamps::kSender;
  InertialLineOptions imu;
  imu.source = "udp://127.0.0.1:0";
  imu.timestamps = LiveTimestamps::kSender;
  auto imu_producer = std::make_unique<InertialLineProducer>(imu);
  const int port = imu_producer->bound_port();
  std::vector<std::unique_ptr<LiveProducer>> producers;
  producers.push_back(std::make_unique<LiveCameraProducer>(camera, dataset.image_size()));
  producers.push_back(std::move(imu_producer));
  LiveMergeOptions merge;
  merge.max_hold_s = kMaxWait_s;
  LiveSensorSource live(std::move(producers), merge);

  SendOptions send;
  send.udp_url = "udp://127.0.0.1:" + std::to_string(port);
  std::thread sender([&] { SendLines(DatasetLines(dataset), send); });

  core::SensorStream replay = core::SensorStream::FromDataset(dataset);
  core::SensorSample expected;
  int compared = 0;
  while (replay.Next(&expected)) {
    core::SensorSample got;
    ASSERT_EQ(live.NextFor(&got, kMaxWait_s), LiveSensorSource::Poll::kSample) << "after " << compared;
    ASSERT_EQ(got.index(), expected.index()) << "sample " << compared;
    ASSERT_EQ(core::TimestampOf(got), core::TimestampOf(expected)) << "sample " << compared;
    if (const auto* f = std::get_if<core::CameraFrame>(&expected)) {
      EXPECT_EQ(cv::norm(std::get<core::CameraFrame>(got).image, f->image, cv::NORM_INF), 0.0);
    } else if (const auto* s = std::get_if<core::InertialSample>(&expected)) {
      EXPECT_EQ(std::get<core::InertialSample>(got).w_S_radps, s->w_S_radps);
      EXPECT_EQ(std::get<core::InertialSample>(got).f_S_mps2, s->f_S_mps2);
    } else {
      const auto& q = std::get<core::OrientationSample>(expected).q_OS;
      EXPECT_NEAR(std::get<core::OrientationSample>(got).q_OS.angularDistance(q), 0.0, 1e-15);
    }
    ++compared;
  }
  core::SensorSample extra;
  EXPECT_EQ(live.NextFor(&extra, kMaxWait_s), LiveSensorSource::Poll::kEnd);
  sender.join();
  for (const LiveSourceStats& s : live.Stats()) {
    EXPECT_EQ(s.late + s.dropped_full + s.malformed, 0) << s.name;
  }
}

}  // namespace
}  // namespace mimic::tools::imu_send
