// The merged sensor stream (core/sensor_stream.h): time order, every sample exactly once,
// lazy decoding, and the documented order at equal timestamps (inertial, orientation, camera).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/dataset_writer.h"
#include "core/error.h"
#include "core/image_folder.h"
#include "core/sensor_stream.h"
#include "tests/test_data.h"

namespace mimic::core {
namespace {

using ::testing::HasSubstr;

const char* const kEurocMicro = "euroc_v1_01_micro";
const char* const kDavisonFrames = "davison_testseq/frames";

// The kinds in the documented tie order.
enum class Kind { kInertial = 0, kOrientation = 1, kCamera = 2 };

Kind KindOf(const SensorSample& sample) {
  if (std::holds_alternative<InertialSample>(sample)) return Kind::kInertial;
  if (std::holds_alternative<OrientationSample>(sample)) return Kind::kOrientation;
  return Kind::kCamera;
}

struct Pulled {
  Kind kind;
  Timestamp_ns t_ns;
};

// Pulls every sample; checks each camera frame decoded to `image_size` when it is given.
std::vector<Pulled> Drain(SensorSource& source, cv::Size image_size = cv::Size()) {
  std::vector<Pulled> pulled;
  SensorSample sample;
  while (source.Next(&sample)) {
    if (const auto* frame = std::get_if<CameraFrame>(&sample)) {
      EXPECT_EQ(frame->image.type(), CV_8UC1) << frame->source;
      if (!image_size.empty()) {
        EXPECT_EQ(frame->image.size(), image_size) << frame->source;
      }
    }
    pulled.push_back({KindOf(sample), TimestampOf(sample)});
  }
  return pulled;
}

std::vector<Timestamp_ns> TimesOf(const std::vector<Pulled>& pulled, Kind kind) {
  std::vector<Timestamp_ns> times;
  for (const Pulled& p : pulled) {
    if (p.kind == kind) times.push_back(p.t_ns);
  }
  return times;
}

template <typename Sample>
std::vector<Timestamp_ns> TimesOf(const std::vector<Sample>& samples) {
  std::vector<Timestamp_ns> times;
  for (const Sample& s : samples) times.push_back(s.t_ns);
  return times;
}

// Time order, and at equal times the documented kind order.
void ExpectMergedOrder(const std::vector<Pulled>& pulled) {
  for (std::size_t i = 1; i < pulled.size(); ++i) {
    const Pulled& a = pulled[i - 1];
    const Pulled& b = pulled[i];
    ASSERT_LE(a.t_ns, b.t_ns) << "sample " << i << " goes back in time";
    if (a.t_ns == b.t_ns) {
      ASSERT_LT(static_cast<int>(a.kind), static_cast<int>(b.kind)) << "sample " << i;
    }
  }
}

TEST(SensorStreamTest, EurocMicroIsTimeOrderedAndHoldsEverySampleOnce) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  SensorStream stream = SensorStream::FromDataset(dataset);
  EXPECT_EQ(stream.size(), 95u + 29120u);
  EXPECT_EQ(stream.remaining(), stream.size());

  const std::vector<Pulled> pulled = Drain(stream, cv::Size(752, 480));
  EXPECT_EQ(pulled.size(), 95u + 29120u);
  EXPECT_EQ(stream.remaining(), 0u);
  ExpectMergedOrder(pulled);
  EXPECT_EQ(TimesOf(pulled, Kind::kCamera), TimesOf(dataset.frames));
  EXPECT_EQ(TimesOf(pulled, Kind::kInertial), TimesOf(dataset.inertial));
  EXPECT_TRUE(TimesOf(pulled, Kind::kOrientation).empty());
  // EuRoC's first image and first IMU row share a timestamp: the inertial sample comes first.
  ASSERT_GE(pulled.size(), 2u);
  EXPECT_EQ(pulled[0].t_ns, 1403715273262142976);
  EXPECT_EQ(pulled[0].kind, Kind::kInertial);
  EXPECT_EQ(pulled[1].t_ns, 1403715273262142976);
  EXPECT_EQ(pulled[1].kind, Kind::kCamera);

  SensorSample sample;
  EXPECT_FALSE(stream.Next(&sample));  // and stays at the end
}

TEST(SensorStreamTest, EurocMicroWindowAndStreamSelection) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  ASSERT_FALSE(dataset.frames.empty());
  SensorStreamOptions window;
  window.begin_ns = dataset.frames.front().t_ns;
  window.end_ns = dataset.frames.back().t_ns;
  window.include_camera = false;
  SensorStream stream = SensorStream::FromDataset(dataset, window);
  // 200 Hz over the 95 frames' 4.7 s span, both ends included: 941 rows of imu0/data.csv.
  const auto expected =
      std::count_if(dataset.inertial.begin(), dataset.inertial.end(), [&](const InertialSample& s) {
        return s.t_ns >= window.begin_ns && s.t_ns <= window.end_ns;
      });
  EXPECT_EQ(expected, 941);
  EXPECT_EQ(stream.size(), static_cast<std::size_t>(expected));
  const std::vector<Pulled> pulled = Drain(stream);
  ASSERT_EQ(pulled.size(), static_cast<std::size_t>(expected));
  EXPECT_EQ(pulled.front().t_ns, window.begin_ns);
  EXPECT_LE(pulled.back().t_ns, window.end_ns);
  EXPECT_TRUE(TimesOf(pulled, Kind::kCamera).empty());

  SensorStreamOptions camera_only;
  camera_only.include_inertial = false;
  EXPECT_EQ(SensorStream::FromDataset(dataset, camera_only).size(), 95u);
}

TEST(SensorStreamTest, DavisonFolderIsCameraOnly) {
  MIMIC_REQUIRE_DATA();
  const ImageFolder folder = LoadImageFolder(test::DataPath(kDavisonFrames), 30.0);
  SensorStream stream = SensorStream::FromImageFolder(folder);
  EXPECT_EQ(stream.size(), 500u);
  SensorSample sample;
  ASSERT_TRUE(stream.Next(&sample));
  const auto* frame = std::get_if<CameraFrame>(&sample);
  ASSERT_NE(frame, nullptr);
  EXPECT_EQ(frame->t_ns, 0);
  EXPECT_EQ(frame->image.size(), cv::Size(320, 240));
  EXPECT_EQ(frame->image.at<uchar>(0, 0), 105);  // as in test_dataset's independent check
  EXPECT_EQ(stream.remaining(), 499u);
}

// A written dataset whose streams share timestamps: the documented order must hold.
TEST(SensorStreamTest, EqualTimestampsFollowTheDocumentedOrder) {
  constexpr int kSize = 8;
  test::ScopedTempDir dir("sensor_stream_ties");
  {
    DatasetWriter writer(dir.path());
    CameraCalibration camera;
    camera.width_px = kSize;
    camera.height_px = kSize;
    camera.fu_px = camera.fv_px = 10.0;
    writer.SetCameraCalibration(camera);
    writer.SetInertialCalibration(InertialCalibration{});
    writer.SetOrientationCalibration(OrientationCalibration{});
    const cv::Mat image(kSize, kSize, CV_8UC1, cv::Scalar(1));
    // Added stream by stream, camera first, so the merge (not insertion order) makes the order.
    writer.AddCameraFrame(10, image);
    writer.AddCameraFrame(30, image);
    writer.AddOrientation({10, Eigen::Quaterniond::Identity()});
    writer.AddOrientation({20, Eigen::Quaterniond::Identity()});
    for (const Timestamp_ns t_ns : {0, 10, 20})
      writer.AddInertial({t_ns, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    writer.Finish();
  }
  const Dataset dataset = LoadDataset(dir.path());
  SensorStream stream = SensorStream::FromDataset(dataset);
  const std::vector<Pulled> pulled = Drain(stream, cv::Size(kSize, kSize));
  const std::vector<std::pair<Kind, Timestamp_ns>> expected = {
      {Kind::kInertial, 0}, {Kind::kInertial, 10}, {Kind::kOrientation, 10},
      {Kind::kCamera, 10},  {Kind::kInertial, 20}, {Kind::kOrientation, 20},
      {Kind::kCamera, 30}};
  ASSERT_EQ(pulled.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(pulled[i].kind, expected[i].first) << "sample " << i;
    EXPECT_EQ(pulled[i].t_ns, expected[i].second) << "sample " << i;
  }
}

TEST(SensorStreamTest, BadImageIsReportedAndConsumed) {
  constexpr int kSize = 8;
  test::ScopedTempDir dir("sensor_stream_bad_image");
  CameraFrameRef bad;
  {
    DatasetWriter writer(dir.path());
    CameraCalibration camera;
    camera.width_px = kSize;
    camera.height_px = kSize;
    camera.fu_px = camera.fv_px = 10.0;
    writer.SetCameraCalibration(camera);
    writer.SetInertialCalibration(InertialCalibration{});
    const cv::Mat image(kSize, kSize, CV_8UC1, cv::Scalar(1));
    bad = writer.AddCameraFrame(10, image);
    writer.AddCameraFrame(20, image);
    writer.Finish();
  }
  std::ofstream(bad.path, std::ios::trunc) << "garbage, not a PNG";
  DatasetReadOptions camera_only;  // no inertial samples were written
  camera_only.inertial_may_be_empty = true;
  SensorStream stream = SensorStream::FromDataset(LoadDataset(dir.path(), camera_only));
  SensorSample sample;
  std::string message;
  try {
    stream.Next(&sample);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr(bad.path));
  ASSERT_TRUE(stream.Next(&sample));
  EXPECT_EQ(TimestampOf(sample), 20);
}

TEST(SensorStreamTest, RefusesHandBuiltStreamsOutOfOrder) {
  Dataset dataset;
  dataset.root = "hand_built";
  dataset.inertial = {{20, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                      {10, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  std::string message;
  try {
    SensorStream::FromDataset(dataset);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_THAT(message, HasSubstr("hand_built"));
  EXPECT_THAT(message, HasSubstr("inertial"));
}

}  // namespace
}  // namespace mimic::core
