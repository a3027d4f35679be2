// Dataset reading and writing (core/dataset.h, core/dataset_writer.h, core/image_folder.h):
// the real EuRoC and Davison data read with their known facts, a written dataset read back
// value for value, and bad input refused with messages that name the file and line or key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/camera_frame_ref.h"
#include "core/dataset.h"
#include "core/dataset_layout.h"
#include "core/dataset_writer.h"
#include "core/error.h"
#include "core/image_folder.h"
#include "tests/test_data.h"

namespace mimic::core {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const char* const kEurocMicro = "euroc_v1_01_micro";
const char* const kDavisonFrames = "davison_testseq/frames";

// Quaternions are normalized on reading, which may change the last bit.
constexpr double kQuaternionTolerance = 1e-12;

// The message of the core::Error that `action` throws; fails the test when it throws nothing
// or another exception type.
std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected core::Error, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected core::Error, nothing was thrown";
  return "";
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void WriteLines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& line : lines) out << line << "\n";
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc | std::ios::binary) << text;
}

// Replaces line `number` (1-based) of a file.
void ReplaceLine(const std::string& path, int number, const std::string& text) {
  std::vector<std::string> lines = ReadLines(path);
  ASSERT_LE(number, static_cast<int>(lines.size())) << path;
  lines[number - 1] = text;
  WriteLines(path, lines);
}

void ExpectExactlyEqual(const Eigen::MatrixXd& expected, const Eigen::MatrixXd& actual) {
  ASSERT_EQ(expected.rows(), actual.rows());
  ASSERT_EQ(expected.cols(), actual.cols());
  for (int r = 0; r < expected.rows(); ++r) {
    for (int c = 0; c < expected.cols(); ++c)
      EXPECT_EQ(expected(r, c), actual(r, c)) << "at (" << r << ", " << c << ")";
  }
}

void ExpectSameRotation(const Eigen::Quaterniond& expected, const Eigen::Quaterniond& actual) {
  EXPECT_NEAR(expected.w(), actual.w(), kQuaternionTolerance);
  EXPECT_NEAR(expected.x(), actual.x(), kQuaternionTolerance);
  EXPECT_NEAR(expected.y(), actual.y(), kQuaternionTolerance);
  EXPECT_NEAR(expected.z(), actual.z(), kQuaternionTolerance);
}

Eigen::Isometry3d Pose(double angle_rad, const Eigen::Vector3d& axis, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  T.translation() = p;
  return T;
}

// A small dataset with every stream, with values that do not print short in decimal.
struct SyntheticDataset {
  static constexpr int kWidth = 64;
  static constexpr int kHeight = 48;
  static constexpr int kFrames = 3;
  static constexpr int kInertial = 10;
  static constexpr int kOrientation = 4;
  static constexpr int kGroundTruth = 3;
  static constexpr Timestamp_ns kStart_ns = 1000000000;
  static constexpr Timestamp_ns kFramePeriod_ns = 33333333;
  static constexpr Timestamp_ns kInertialPeriod_ns = 5000000;
  static constexpr Timestamp_ns kOrientationPeriod_ns = 8333333;

  CameraCalibration camera;
  InertialCalibration inertial_calibration;
  OrientationCalibration orientation_calibration;
  std::vector<cv::Mat> images;
  std::vector<InertialSample> inertial;
  std::vector<OrientationSample> orientation;
  std::vector<EurocGroundTruthSample> ground_truth;
  std::vector<MarkerEvent> marker_events;
  MarkerMap markers;

  SyntheticDataset() {
    camera.width_px = kWidth;
    camera.height_px = kHeight;
    camera.fu_px = 100.0 / 3.0;
    camera.fv_px = EIGEN_PI * 10.0;
    camera.cu_px = 31.5;
    camera.cv_px = 23.0 + 1.0 / 7.0;
    camera.distortion = DistortionModel::kRadialTangential;
    camera.radtan = Eigen::Vector4d(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05);
    camera.T_BS = Pose(0.3, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, -0.2, 1.0 / 3.0));
    camera.rate_hz = 30.0;
    camera.exposure_s = 0.02;
    camera.noise_sigma_grey = 2.5;

    inertial_calibration.T_BS =
        Pose(-1.1, Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1e-3, 0, -0.05));
    inertial_calibration.rate_hz = 200.0;
    inertial_calibration.gyroscope_noise_density = 1.6968e-04;
    inertial_calibration.gyroscope_random_walk = 1.9393e-05;
    inertial_calibration.accelerometer_noise_density = 2.0e-3;
    inertial_calibration.accelerometer_random_walk = 3.0e-3;

    const double deg = EIGEN_PI / 180.0;
    orientation_calibration.T_BS =
        Pose(0.7, Eigen::Vector3d(3, -1, 2), Eigen::Vector3d(0, 0.02, 0));
    orientation_calibration.rate_hz = 120.0;
    orientation_calibration.pitch_roll_noise_rad = 0.25 * deg;
    orientation_calibration.yaw_noise_rad = 1.0 * deg;
    orientation_calibration.resolution_rad = 0.03 * deg;

    for (int k = 0; k < kFrames; ++k) {
      cv::Mat image(kHeight, kWidth, CV_8UC1);
      for (int r = 0; r < kHeight; ++r) {
        for (int c = 0; c < kWidth; ++c)
          image.at<uchar>(r, c) = static_cast<uchar>((7 * r + 3 * c + 11 * k) % 256);
      }
      images.push_back(image);
    }
    for (int k = 0; k < kInertial; ++k) {
      InertialSample s;
      s.t_ns = kStart_ns + k * kInertialPeriod_ns;
      s.w_S_radps = Eigen::Vector3d(0.1 * k + 1.0 / 3.0, -EIGEN_PI / 7.0 * k, 1e-7 * k);
      s.f_S_mps2 = Eigen::Vector3d(9.81 + k / 7.0, -0.0013 * k, std::sqrt(2.0) * k);
      inertial.push_back(s);
    }
    for (int k = 0; k < kOrientation; ++k) {
      OrientationSample s;
      s.t_ns = kStart_ns + k * kOrientationPeriod_ns;
      s.q_OS = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.1 + k / 3.0, Eigen::Vector3d(1, -2, 0.5).normalized()));
      orientation.push_back(s);
    }
    for (int k = 0; k < kGroundTruth; ++k) {
      EurocGroundTruthSample s;
      s.pose.t_ns = FrameTime(k);
      s.pose.p_RB = Eigen::Vector3d(0.878895 + k / 3.0, 2.1834, -0.948427 * k);
      s.pose.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * k + 0.01, Eigen::Vector3d(0, 0, 1)));
      s.v_RB_mps = Eigen::Vector3d(1.0 / 7.0, 0, -k);
      s.gyro_bias_radps = Eigen::Vector3d(-0.00224703, 0.0215352, 0.0770299);
      s.accel_bias_mps2 = Eigen::Vector3d(-0.0180115, 0.0659796, 0.0309774 * k);
      ground_truth.push_back(s);
    }
    marker_events = {{kStart_ns + 10, 1}, {kStart_ns + 2 * kFramePeriod_ns, 2}};
    markers.floor_markers = {{1, -1.0, 0.5}, {2, 1.0 / 3.0, -2.75}};
    markers.objects = {{"box_corner", Eigen::Vector3d(0.0, -1.45, 1.0)},
                       {"screen corner", Eigen::Vector3d(0.105, 0.07425, 1.0 / 3.0)}};
  }

  static Timestamp_ns FrameTime(int k) { return kStart_ns + k * kFramePeriod_ns; }

  void Write(const std::string& dir) const {
    DatasetWriter writer(dir);
    writer.SetCameraCalibration(camera);
    writer.SetInertialCalibration(inertial_calibration);
    writer.SetOrientationCalibration(orientation_calibration);
    writer.SetMarkers(markers);
    for (int k = 0; k < kFrames; ++k) writer.AddCameraFrame(FrameTime(k), images[k]);
    for (const InertialSample& s : inertial) writer.AddInertial(s);
    for (const OrientationSample& s : orientation) writer.AddOrientation(s);
    for (const EurocGroundTruthSample& s : ground_truth) writer.AddGroundTruth(s);
    for (const MarkerEvent& e : marker_events) writer.AddMarkerEvent(e);
    writer.Finish();
  }
};

// ---------------------------------------------------------------------------------------
// The real EuRoC data (facts read with head/tail/wc from the files themselves).

TEST(DatasetEurocTest, HasTheRecordedStreams) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  EXPECT_EQ(dataset.frames.size(), 95u);
  EXPECT_EQ(dataset.inertial.size(), 29120u);
  ASSERT_TRUE(dataset.has_ground_truth());
  EXPECT_EQ(dataset.ground_truth.size(), 2895u);
  EXPECT_FALSE(dataset.has_orientation());
  EXPECT_TRUE(dataset.orientation.empty());
  EXPECT_TRUE(dataset.marker_events.empty());
  EXPECT_TRUE(dataset.markers.empty());
}

TEST(DatasetEurocTest, TimestampsMatchTheFiles) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  ASSERT_FALSE(dataset.frames.empty());
  ASSERT_FALSE(dataset.inertial.empty());
  ASSERT_FALSE(dataset.ground_truth.empty());
  EXPECT_EQ(dataset.frames.front().t_ns, 1403715273262142976);
  EXPECT_EQ(dataset.frames.back().t_ns, 1403715277962142976);
  EXPECT_EQ(dataset.inertial.front().t_ns, 1403715273262142976);
  EXPECT_EQ(dataset.inertial.back().t_ns, 1403715418857143040);
  EXPECT_EQ(dataset.ground_truth.front().pose.t_ns, 1403715273262142976);
  EXPECT_EQ(dataset.ground_truth.back().pose.t_ns, 1403715417962142976);
  // Frames are referenced in cam0/data/, named after their timestamps.
  EXPECT_EQ(fs::path(dataset.frames.front().path),
            fs::path(test::DataPath(kEurocMicro)) / "mav0/cam0/data/1403715273262142976.png");
}

TEST(DatasetEurocTest, FirstInertialRowIsReadExactly) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  ASSERT_FALSE(dataset.inertial.empty());
  const InertialSample& s = dataset.inertial.front();
  EXPECT_EQ(s.w_S_radps,
            Eigen::Vector3d(-0.0020943951023931952, 0.017453292519943295, 0.07749261878854824));
  EXPECT_EQ(s.f_S_mps2,
            Eigen::Vector3d(9.0874956666666655, 0.13075533333333333, -3.6938381666666662));
}

TEST(DatasetEurocTest, FirstImageDecodesGrey) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  ASSERT_FALSE(dataset.frames.empty());
  const CameraFrame frame = LoadCameraFrame(dataset.frames.front(), dataset.image_size());
  EXPECT_EQ(frame.t_ns, 1403715273262142976);
  EXPECT_EQ(frame.source, dataset.frames.front().path);
  ASSERT_EQ(frame.image.type(), CV_8UC1);
  EXPECT_EQ(frame.image.cols, 752);
  EXPECT_EQ(frame.image.rows, 480);
  // Pixel values from an independent decoder (Python zlib + PNG unfiltering), (row, col).
  EXPECT_EQ(frame.image.at<uchar>(0, 0), 77);
  EXPECT_EQ(frame.image.at<uchar>(100, 200), 83);
  EXPECT_EQ(frame.image.at<uchar>(240, 376), 89);
  EXPECT_EQ(frame.image.at<uchar>(479, 751), 190);
}

TEST(DatasetEurocTest, CalibrationMatchesSensorYaml) {
  MIMIC_REQUIRE_DATA();
  const Dataset dataset = LoadDataset(test::DataPath(kEurocMicro));
  const CameraCalibration& cam = dataset.camera;
  EXPECT_EQ(cam.width_px, 752);
  EXPECT_EQ(cam.height_px, 480);
  EXPECT_EQ(cam.fu_px, 458.654);
  EXPECT_EQ(cam.fv_px, 457.296);
  EXPECT_EQ(cam.cu_px, 367.215);
  EXPECT_EQ(cam.cv_px, 248.375);
  EXPECT_EQ(cam.distortion, DistortionModel::kRadialTangential);
  EXPECT_EQ(cam.radtan, Eigen::Vector4d(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05));
  EXPECT_EQ(cam.rate_hz, 20.0);
  EXPECT_EQ(cam.T_BS.matrix()(0, 0), 0.0148655429818);
  EXPECT_EQ(cam.T_BS.matrix()(0, 1), -0.999880929698);
  EXPECT_EQ(cam.T_BS.matrix()(2, 2), 0.999660727178);
  EXPECT_EQ(cam.T_BS.translation(),
            Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949));

  const InertialCalibration& imu = dataset.inertial_calibration;
  EXPECT_EQ(imu.rate_hz, 200.0);
  EXPECT_EQ(imu.gyroscope_noise_density, 1.6968e-04);
  EXPECT_EQ(imu.gyroscope_random_walk, 1.9393e-05);
  EXPECT_EQ(imu.accelerometer_noise_density, 2.0000e-3);
  EXPECT_EQ(imu.accelerometer_random_walk, 3.0000e-3);
  EXPECT_TRUE(imu.T_BS.matrix().isIdentity(0.0));
}

// A part of the real dataset written by WriteDataset reads back the same, with EuRoC's header.
TEST(DatasetEurocTest, RewrittenSubsetReadsBackTheSame) {
  MIMIC_REQUIRE_DATA();
  constexpr std::size_t kFramesKept = 2;
  constexpr std::size_t kInertialKept = 25;
  Dataset subset = LoadDataset(test::DataPath(kEurocMicro));
  subset.frames.resize(kFramesKept);
  subset.inertial.resize(kInertialKept);
  subset.ground_truth.resize(kFramesKept);
  test::ScopedTempDir dir("dataset_euroc_subset");
  WriteDataset(subset, dir.path());

  const Dataset back = LoadDataset(dir.path());
  ASSERT_EQ(back.frames.size(), kFramesKept);
  ASSERT_EQ(back.inertial.size(), kInertialKept);
  ASSERT_EQ(back.ground_truth.size(), kFramesKept);
  for (std::size_t i = 0; i < kInertialKept; ++i) {
    EXPECT_EQ(back.inertial[i].t_ns, subset.inertial[i].t_ns);
    EXPECT_EQ(back.inertial[i].w_S_radps, subset.inertial[i].w_S_radps);
    EXPECT_EQ(back.inertial[i].f_S_mps2, subset.inertial[i].f_S_mps2);
  }
  for (std::size_t i = 0; i < kFramesKept; ++i) {
    EXPECT_EQ(back.frames[i].t_ns, subset.frames[i].t_ns);
    const cv::Mat original = LoadCameraFrame(subset.frames[i]).image;
    const cv::Mat copy = LoadCameraFrame(back.frames[i], back.image_size()).image;
    EXPECT_EQ(cv::norm(original, copy, cv::NORM_INF), 0.0) << "frame " << i;
  }
  EXPECT_EQ(back.camera.fu_px, subset.camera.fu_px);
  ExpectExactlyEqual(subset.camera.T_BS.matrix(), back.camera.T_BS.matrix());
  EXPECT_EQ(back.inertial_calibration.gyroscope_random_walk,
            subset.inertial_calibration.gyroscope_random_walk);
  // EuRoC tools key on the header lines; they must be EuRoC's own.
  const DatasetLayout original(test::DataPath(kEurocMicro));
  const DatasetLayout written(dir.path());
  EXPECT_EQ(ReadLines(written.InertialCsv()).front(), ReadLines(original.InertialCsv()).front());
  EXPECT_EQ(ReadLines(written.CameraCsv()).front(), ReadLines(original.CameraCsv()).front());
  EXPECT_EQ(ReadLines(written.GroundTruthCsv()).front(),
            ReadLines(original.GroundTruthCsv()).front());
  EXPECT_EQ(ReadLines(written.CameraYaml()).front(), "%YAML:1.0");
}

// ---------------------------------------------------------------------------------------
// Davison's image folder.

TEST(ImageFolderTest, DavisonSequenceAt30Hz) {
  MIMIC_REQUIRE_DATA();
  constexpr double kRate_hz = 30.0;
  const ImageFolder folder = LoadImageFolder(test::DataPath(kDavisonFrames), kRate_hz);
  ASSERT_EQ(folder.frames.size(), 500u);
  EXPECT_EQ(folder.rate_hz, kRate_hz);
  EXPECT_EQ(folder.frames.front().t_ns, 0);
  EXPECT_EQ(folder.frames[1].t_ns, 33333333);
  EXPECT_EQ(folder.frames[2].t_ns, 66666667);         // rounded, not truncated
  EXPECT_EQ(folder.frames.back().t_ns, 16633333333);  // round(499e9 / 30)
  EXPECT_EQ(fs::path(folder.frames.front().path).filename(), "rawoutput0000.pgm");
  EXPECT_EQ(fs::path(folder.frames[10].path).filename(), "rawoutput0010.pgm");
  EXPECT_EQ(fs::path(folder.frames.back().path).filename(), "rawoutput0499.pgm");
}

TEST(ImageFolderTest, DavisonFirstFrameDecodes) {
  MIMIC_REQUIRE_DATA();
  const ImageFolder folder = LoadImageFolder(test::DataPath(kDavisonFrames), 30.0);
  ASSERT_FALSE(folder.frames.empty());
  const CameraFrame frame = LoadCameraFrame(folder.frames.front(), cv::Size(320, 240));
  ASSERT_EQ(frame.image.type(), CV_8UC1);
  EXPECT_EQ(frame.image.cols, 320);
  EXPECT_EQ(frame.image.rows, 240);
  // Pixel values read from the binary PGM by an independent Python check, (row, col).
  EXPECT_EQ(frame.image.at<uchar>(0, 0), 105);
  EXPECT_EQ(frame.image.at<uchar>(100, 200), 69);
  EXPECT_EQ(frame.image.at<uchar>(120, 160), 65);
  EXPECT_EQ(frame.image.at<uchar>(239, 319), 212);
}

TEST(ImageFolderTest, FiltersByExtensionIgnoringCaseAndSortsByName) {
  test::ScopedTempDir dir("image_folder_filter");
  const cv::Mat image(4, 4, CV_8UC1, cv::Scalar(7));
  ASSERT_TRUE(cv::imwrite(dir.Join("b.PNG"), image));
  ASSERT_TRUE(cv::imwrite(dir.Join("a.png"), image));
  ASSERT_TRUE(cv::imwrite(dir.Join("c.pgm"), image));
  WriteText(dir.Join("notes.txt"), "not an image");
  const ImageFolder pngs = LoadImageFolder(dir.path(), 10.0, {".png"});
  ASSERT_EQ(pngs.frames.size(), 2u);
  EXPECT_EQ(fs::path(pngs.frames[0].path).filename(), "a.png");
  EXPECT_EQ(fs::path(pngs.frames[1].path).filename(), "b.PNG");
  EXPECT_EQ(pngs.frames[1].t_ns, 100000000);
  EXPECT_EQ(LoadImageFolder(dir.path(), 10.0).frames.size(), 3u);  // default: every image type
}

TEST(ImageFolderTest, RefusesMissingOrEmptyFolderAndBadRate) {
  test::ScopedTempDir dir("image_folder_errors");
  const std::string missing = dir.Join("no_such_folder");
  EXPECT_THAT(ErrorOf([&] { LoadImageFolder(missing, 30.0); }), HasSubstr(missing));
  WriteText(dir.Join("readme.txt"), "no images here");
  const std::string empty_message = ErrorOf([&] { LoadImageFolder(dir.path(), 30.0); });
  EXPECT_THAT(empty_message, HasSubstr(dir.path()));
  EXPECT_THAT(empty_message, HasSubstr("no images"));
  EXPECT_THAT(ErrorOf([&] { LoadImageFolder(dir.path(), 0.0); }), HasSubstr("positive"));
  EXPECT_THAT(ErrorOf([&] { LoadImageFolder(dir.path(), std::nan("")); }), HasSubstr("positive"));
}

// ---------------------------------------------------------------------------------------
// Writing and reading back.

TEST(DatasetWriterTest, RoundTripKeepsEveryValue) {
  const SyntheticDataset expected;
  test::ScopedTempDir dir("dataset_round_trip");
  expected.Write(dir.path());
  const Dataset back = LoadDataset(dir.path());

  EXPECT_EQ(back.root, dir.path());
  const CameraCalibration& cam = back.camera;
  EXPECT_EQ(cam.width_px, expected.camera.width_px);
  EXPECT_EQ(cam.height_px, expected.camera.height_px);
  EXPECT_EQ(cam.fu_px, expected.camera.fu_px);
  EXPECT_EQ(cam.fv_px, expected.camera.fv_px);
  EXPECT_EQ(cam.cu_px, expected.camera.cu_px);
  EXPECT_EQ(cam.cv_px, expected.camera.cv_px);
  EXPECT_EQ(cam.distortion, expected.camera.distortion);
  EXPECT_EQ(cam.radtan, expected.camera.radtan);
  EXPECT_EQ(cam.rate_hz, expected.camera.rate_hz);
  EXPECT_EQ(cam.exposure_s, expected.camera.exposure_s);
  EXPECT_EQ(cam.noise_sigma_grey, expected.camera.noise_sigma_grey);
  ExpectExactlyEqual(expected.camera.T_BS.matrix(), cam.T_BS.matrix());

  const InertialCalibration& imu = back.inertial_calibration;
  ExpectExactlyEqual(expected.inertial_calibration.T_BS.matrix(), imu.T_BS.matrix());
  EXPECT_EQ(imu.rate_hz, expected.inertial_calibration.rate_hz);
  EXPECT_EQ(imu.gyroscope_noise_density, expected.inertial_calibration.gyroscope_noise_density);
  EXPECT_EQ(imu.gyroscope_random_walk, expected.inertial_calibration.gyroscope_random_walk);
  EXPECT_EQ(imu.accelerometer_noise_density,
            expected.inertial_calibration.accelerometer_noise_density);
  EXPECT_EQ(imu.accelerometer_random_walk, expected.inertial_calibration.accelerometer_random_walk);

  ASSERT_TRUE(back.has_orientation());
  const OrientationCalibration& orient = *back.orientation_calibration;
  ExpectExactlyEqual(expected.orientation_calibration.T_BS.matrix(), orient.T_BS.matrix());
  EXPECT_EQ(orient.rate_hz, expected.orientation_calibration.rate_hz);
  EXPECT_EQ(orient.pitch_roll_noise_rad, expected.orientation_calibration.pitch_roll_noise_rad);
  EXPECT_EQ(orient.yaw_noise_rad, expected.orientation_calibration.yaw_noise_rad);
  EXPECT_EQ(orient.resolution_rad, expected.orientation_calibration.resolution_rad);

  ASSERT_EQ(back.frames.size(), static_cast<std::size_t>(SyntheticDataset::kFrames));
  for (int k = 0; k < SyntheticDataset::kFrames; ++k) {
    EXPECT_EQ(back.frames[k].t_ns, SyntheticDataset::FrameTime(k));
    const cv::Mat image = LoadCameraFrame(back.frames[k], back.image_size()).image;
    EXPECT_EQ(cv::norm(image, expected.images[k], cv::NORM_INF), 0.0) << "frame " << k;
  }

  ASSERT_EQ(back.inertial.size(), expected.inertial.size());
  for (std::size_t i = 0; i < expected.inertial.size(); ++i) {
    EXPECT_EQ(back.inertial[i].t_ns, expected.inertial[i].t_ns);
    EXPECT_EQ(back.inertial[i].w_S_radps, expected.inertial[i].w_S_radps) << "sample " << i;
    EXPECT_EQ(back.inertial[i].f_S_mps2, expected.inertial[i].f_S_mps2) << "sample " << i;
  }

  ASSERT_EQ(back.orientation.size(), expected.orientation.size());
  for (std::size_t i = 0; i < expected.orientation.size(); ++i) {
    EXPECT_EQ(back.orientation[i].t_ns, expected.orientation[i].t_ns);
    ExpectSameRotation(expected.orientation[i].q_OS, back.orientation[i].q_OS);
  }

  ASSERT_EQ(back.ground_truth.size(), expected.ground_truth.size());
  for (std::size_t i = 0; i < expected.ground_truth.size(); ++i) {
    const EurocGroundTruthSample& e = expected.ground_truth[i];
    const EurocGroundTruthSample& a = back.ground_truth[i];
    EXPECT_EQ(a.pose.t_ns, e.pose.t_ns);
    EXPECT_EQ(a.pose.p_RB, e.pose.p_RB);
    ExpectSameRotation(e.pose.q_RB, a.pose.q_RB);
    EXPECT_EQ(a.v_RB_mps, e.v_RB_mps);
    EXPECT_EQ(a.gyro_bias_radps, e.gyro_bias_radps);
    EXPECT_EQ(a.accel_bias_mps2, e.accel_bias_mps2);
  }

  ASSERT_EQ(back.marker_events.size(), expected.marker_events.size());
  for (std::size_t i = 0; i < expected.marker_events.size(); ++i) {
    EXPECT_EQ(back.marker_events[i].t_ns, expected.marker_events[i].t_ns);
    EXPECT_EQ(back.marker_events[i].marker_id, expected.marker_events[i].marker_id);
  }
  ASSERT_EQ(back.markers.floor_markers.size(), expected.markers.floor_markers.size());
  for (std::size_t i = 0; i < expected.markers.floor_markers.size(); ++i) {
    EXPECT_EQ(back.markers.floor_markers[i].id, expected.markers.floor_markers[i].id);
    EXPECT_EQ(back.markers.floor_markers[i].x_W_m, expected.markers.floor_markers[i].x_W_m);
    EXPECT_EQ(back.markers.floor_markers[i].z_W_m, expected.markers.floor_markers[i].z_W_m);
  }
  ASSERT_EQ(back.markers.objects.size(), expected.markers.objects.size());
  for (std::size_t i = 0; i < expected.markers.objects.size(); ++i) {
    EXPECT_EQ(back.markers.objects[i].name, expected.markers.objects[i].name);
    EXPECT_EQ(back.markers.objects[i].p_W_m, expected.markers.objects[i].p_W_m);
  }
}

TEST(DatasetWriterTest, EmptyOptionalStreamsReadBack) {
  const SyntheticDataset synthetic;
  test::ScopedTempDir dir("dataset_minimal");
  {
    DatasetWriter writer(dir.path());
    writer.SetCameraCalibration(synthetic.camera);
    writer.SetInertialCalibration(synthetic.inertial_calibration);
    writer.SetMarkers(MarkerMap{});  // written as empty lists
    writer.AddCameraFrame(0, synthetic.images[0]);
    writer.Finish();
  }
  // No inertial samples: read back by a reader told the inertial sensor is absent (otherwise
  // an empty imu0 is an error, DatasetErrorTest.SensorFilesWithoutSamples).
  DatasetReadOptions no_inertial;
  no_inertial.inertial_may_be_empty = true;
  const Dataset back = LoadDataset(dir.path(), no_inertial);
  EXPECT_EQ(back.frames.size(), 1u);
  EXPECT_TRUE(back.inertial.empty());
  EXPECT_FALSE(back.has_orientation());
  EXPECT_FALSE(back.has_ground_truth());
  EXPECT_TRUE(back.markers.empty());
  EXPECT_FALSE(fs::exists(DatasetLayout(dir.path()).OrientationCsv()));
}

TEST(DatasetWriterTest, RefusesSamplesOutOfOrderAndBadFrames) {
  const SyntheticDataset synthetic;
  test::ScopedTempDir dir("dataset_writer_refuses");
  DatasetWriter writer(dir.path());
  const DatasetLayout& layout = writer.layout();
  writer.SetCameraCalibration(synthetic.camera);
  writer.AddCameraFrame(100, synthetic.images[0]);
  EXPECT_THAT(ErrorOf([&] { writer.AddCameraFrame(100, synthetic.images[1]); }),
              HasSubstr(layout.CameraCsv()));
  const cv::Mat colour(SyntheticDataset::kHeight, SyntheticDataset::kWidth, CV_8UC3,
                       cv::Scalar::all(0));
  EXPECT_THAT(ErrorOf([&] { writer.AddCameraFrame(200, colour); }), HasSubstr("grey"));
  const cv::Mat small(2, 2, CV_8UC1, cv::Scalar(0));
  EXPECT_THAT(ErrorOf([&] { writer.AddCameraFrame(300, small); }), HasSubstr("2x2"));

  writer.AddInertial(synthetic.inertial[1]);
  EXPECT_THAT(ErrorOf([&] { writer.AddInertial(synthetic.inertial[0]); }),
              HasSubstr(layout.InertialCsv()));
  InertialSample not_finite = synthetic.inertial[2];
  not_finite.f_S_mps2.y() = std::nan("");
  EXPECT_THAT(ErrorOf([&] { writer.AddInertial(not_finite); }), HasSubstr("non-finite"));
  writer.AddOrientation(synthetic.orientation[1]);
  EXPECT_THAT(ErrorOf([&] { writer.AddOrientation(synthetic.orientation[1]); }),
              HasSubstr(layout.OrientationCsv()));
  writer.AddMarkerEvent({500, 1});
  EXPECT_THAT(ErrorOf([&] {
                writer.AddMarkerEvent({400, 2});
              }),
              HasSubstr(layout.MarkerEventsCsv()));
}

TEST(DatasetWriterTest, FinishRequiresCalibrationsAndKnownMarkers) {
  const SyntheticDataset synthetic;
  test::ScopedTempDir dir("dataset_writer_finish");
  {
    DatasetWriter writer(dir.Join("no_camera"));
    writer.SetInertialCalibration(synthetic.inertial_calibration);
    EXPECT_THAT(ErrorOf([&] { writer.Finish(); }), HasSubstr(writer.layout().CameraYaml()));
  }
  {
    DatasetWriter writer(dir.Join("no_imu"));
    writer.SetCameraCalibration(synthetic.camera);
    EXPECT_THAT(ErrorOf([&] { writer.Finish(); }), HasSubstr(writer.layout().InertialYaml()));
  }
  {
    DatasetWriter writer(dir.Join("orientation_without_calibration"));
    writer.SetCameraCalibration(synthetic.camera);
    writer.SetInertialCalibration(synthetic.inertial_calibration);
    writer.AddOrientation(synthetic.orientation[0]);
    EXPECT_THAT(ErrorOf([&] { writer.Finish(); }), HasSubstr(writer.layout().OrientationYaml()));
  }
  {
    DatasetWriter writer(dir.Join("unknown_marker"));
    writer.SetCameraCalibration(synthetic.camera);
    writer.SetInertialCalibration(synthetic.inertial_calibration);
    writer.SetMarkers(synthetic.markers);
    writer.AddMarkerEvent({0, 99});
    const std::string message = ErrorOf([&] { writer.Finish(); });
    EXPECT_THAT(message, HasSubstr(writer.layout().MarkerEventsCsv()));
    EXPECT_THAT(message, HasSubstr("99"));
    // Refused before anything was written: the folder is not a dataset.
    EXPECT_FALSE(fs::exists(writer.layout().CameraCsv()));
  }
  {
    DatasetWriter writer(dir.Join("finished"));
    writer.SetCameraCalibration(synthetic.camera);
    writer.SetInertialCalibration(synthetic.inertial_calibration);
    writer.Finish();
    EXPECT_THAT(ErrorOf([&] { writer.AddInertial(synthetic.inertial[0]); }), HasSubstr("finished"));
  }
}

// ---------------------------------------------------------------------------------------
// Bad input: every error names the file, and the line or key.

class DatasetErrorTest : public ::testing::Test {
 protected:
  DatasetErrorTest()
      : dir_("dataset_errors_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())),
        layout_(dir_.Join("dataset")) {
    SyntheticDataset().Write(layout_.root());
  }

  std::string LoadError() const {
    return ErrorOf([&] { LoadDataset(layout_.root()); });
  }

  test::ScopedTempDir dir_;
  DatasetLayout layout_;
};

TEST_F(DatasetErrorTest, SyntheticDatasetLoadsUnchanged) {
  // The baseline of the tests below: the unmodified dataset is valid.
  EXPECT_NO_THROW(LoadDataset(layout_.root()));
}

TEST_F(DatasetErrorTest, MissingDatasetFolder) {
  const std::string missing = dir_.Join("no_such_dataset");
  EXPECT_THAT(ErrorOf([&] { LoadDataset(missing); }), HasSubstr(missing));
}

TEST_F(DatasetErrorTest, FolderWithoutMav0) {
  const std::string message = ErrorOf([&] { LoadDataset(dir_.path()); });
  EXPECT_THAT(message, HasSubstr("mav0"));
}

TEST_F(DatasetErrorTest, MissingCameraCsv) {
  fs::remove(layout_.CameraCsv());
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.CameraCsv()));
  EXPECT_THAT(message, HasSubstr("missing"));
}

TEST_F(DatasetErrorTest, MissingInertialSensorYaml) {
  fs::remove(layout_.InertialYaml());
  EXPECT_THAT(LoadError(), HasSubstr(layout_.InertialYaml()));
}

TEST_F(DatasetErrorTest, TruncatedRow) {
  const std::vector<std::string> lines = ReadLines(layout_.InertialCsv());
  ASSERT_GE(lines.size(), 3u);
  ReplaceLine(layout_.InertialCsv(), 3,
              lines[2].substr(0, lines[2].find(',', lines[2].find(',') + 1)));
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.InertialCsv() + ":3:"));
  EXPECT_THAT(message, HasSubstr("expected 7"));
}

TEST_F(DatasetErrorTest, NonNumericField) {
  ReplaceLine(layout_.InertialCsv(), 2, "1000000000,0.1,abc,0.3,9.8,0,0");
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.InertialCsv() + ":2:"));
  EXPECT_THAT(message, HasSubstr("'abc' is not a number"));
}

TEST_F(DatasetErrorTest, NonFiniteValue) {
  ReplaceLine(layout_.OrientationCsv(), 4, "1016666666,nan,0,0,1");
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.OrientationCsv() + ":4:"));
  EXPECT_THAT(message, HasSubstr("not finite"));
}

TEST_F(DatasetErrorTest, NonUnitQuaternion) {
  ReplaceLine(layout_.OrientationCsv(), 2, "1000000000,2,0,0,0");
  EXPECT_THAT(LoadError(), HasSubstr(layout_.OrientationCsv() + ":2:"));
}

TEST_F(DatasetErrorTest, TimestampsGoingBackwards) {
  std::vector<std::string> lines = ReadLines(layout_.InertialCsv());
  ASSERT_GE(lines.size(), 4u);
  std::swap(lines[2], lines[3]);  // rows 2 and 3 of the data: t1, t2 become t2, t1
  WriteLines(layout_.InertialCsv(), lines);
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.InertialCsv() + ":4:"));
  EXPECT_THAT(message, HasSubstr("not after"));
}

TEST_F(DatasetErrorTest, DuplicatedTimestamp) {
  const Timestamp_ns t_ns = SyntheticDataset::FrameTime(0);
  const std::string row = std::to_string(t_ns) + "," + std::to_string(t_ns) + ".png";
  ReplaceLine(layout_.CameraCsv(), 3, row);
  EXPECT_THAT(LoadError(), HasSubstr(layout_.CameraCsv() + ":3:"));
}

TEST_F(DatasetErrorTest, MarkerEventsGoingBackwards) {
  std::vector<std::string> lines = ReadLines(layout_.MarkerEventsCsv());
  ASSERT_EQ(lines.size(), 3u);
  std::swap(lines[1], lines[2]);
  WriteLines(layout_.MarkerEventsCsv(), lines);
  EXPECT_THAT(LoadError(), HasSubstr(layout_.MarkerEventsCsv() + ":3:"));
}

TEST_F(DatasetErrorTest, FilenameNotMatchingTimestamp) {
  const Timestamp_ns t_ns = SyntheticDataset::FrameTime(1);
  ReplaceLine(layout_.CameraCsv(), 3,
              std::to_string(t_ns) + "," + std::to_string(SyntheticDataset::FrameTime(2)) + ".png");
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.CameraCsv() + ":3:"));
  EXPECT_THAT(message, HasSubstr("does not match the timestamp"));
}

TEST_F(DatasetErrorTest, FilenameOutsideTheImageFolder) {
  const Timestamp_ns t_ns = SyntheticDataset::FrameTime(0);
  ReplaceLine(layout_.CameraCsv(), 2,
              std::to_string(t_ns) + ",../" + std::to_string(t_ns) + ".png");
  EXPECT_THAT(LoadError(), HasSubstr(layout_.CameraCsv() + ":2:"));
}

TEST_F(DatasetErrorTest, ListedImageMissing) {
  const std::string image = (fs::path(layout_.CameraImageDir()) /
                             (std::to_string(SyntheticDataset::FrameTime(1)) + ".png"))
                                .string();
  fs::remove(image);
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.CameraCsv() + ":3:"));
  EXPECT_THAT(message, HasSubstr(image));
}

TEST_F(DatasetErrorTest, ImageThatDoesNotDecode) {
  const Dataset dataset = LoadDataset(layout_.root());
  ASSERT_EQ(dataset.frames.size(), static_cast<std::size_t>(SyntheticDataset::kFrames));
  WriteText(dataset.frames[1].path, "this is not a PNG file");
  const std::string message = ErrorOf([&] { LoadCameraFrame(dataset.frames[1]); });
  EXPECT_THAT(message, HasSubstr(dataset.frames[1].path));
  EXPECT_THAT(message, HasSubstr("cannot decode"));
  fs::remove(dataset.frames[1].path);
  EXPECT_THAT(ErrorOf([&] { LoadCameraFrame(dataset.frames[1]); }), HasSubstr("not found"));
}

TEST_F(DatasetErrorTest, ImageOfTheWrongSize) {
  const Dataset dataset = LoadDataset(layout_.root());
  ASSERT_FALSE(dataset.frames.empty());
  const cv::Size wrong(dataset.image_size().width + 1, dataset.image_size().height);
  EXPECT_THAT(ErrorOf([&] { LoadCameraFrame(dataset.frames[0], wrong); }),
              HasSubstr(dataset.frames[0].path));
}

// Issue 23: a finite but absurd reading is refused where it enters, naming the line (1e300
// used to end in a CHECK in the estimator, 1e10 in a run 1e9 m off with 0 unhealthy frames).
TEST_F(DatasetErrorTest, InertialReadingBeyondThePlausibleRange) {
  ReplaceLine(layout_.InertialCsv(), 3, "1005000000,0.1,0.2,0.3,1e300,9.8,0");
  std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.InertialCsv() + ":3:"));
  EXPECT_THAT(message, HasSubstr("specific force x 1e+300 m/s^2 is beyond the plausible"));
  ReplaceLine(layout_.InertialCsv(), 3, "1005000000,0.1,-1e10,0.3,0,9.8,0");
  message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.InertialCsv() + ":3:"));
  EXPECT_THAT(message, HasSubstr("angular rate y -1e+10 rad/s"));
  // The bound is the configured one: just inside it the row reads, just beyond it does not.
  DatasetReadOptions options;
  options.ranges.max_angular_rate_radps = 1000.0;
  ReplaceLine(layout_.InertialCsv(), 3, "1005000000,0.1,-1000,0.3,0,9.8,0");
  EXPECT_NO_THROW(LoadDataset(layout_.root(), options));
  ReplaceLine(layout_.InertialCsv(), 3, "1005000000,0.1,-1000.5,0.3,0,9.8,0");
  EXPECT_THAT(ErrorOf([&] { LoadDataset(layout_.root(), options); }),
              HasSubstr(layout_.InertialCsv() + ":3:"));
}

// Issue 23: a sensor file without data rows is an error, not a run without that sensor; a run
// that uses no inertial sensor may say so.
TEST_F(DatasetErrorTest, SensorFilesWithoutSamples) {
  const std::vector<std::string> inertial = ReadLines(layout_.InertialCsv());
  WriteLines(layout_.InertialCsv(), {inertial[0]});  // the header only
  EXPECT_THAT(LoadError(), HasSubstr(layout_.InertialCsv() + ": no inertial samples"));
  DatasetReadOptions no_inertial;
  no_inertial.inertial_may_be_empty = true;
  EXPECT_TRUE(LoadDataset(layout_.root(), no_inertial).inertial.empty());
  WriteText(layout_.InertialCsv(), "");  // 0 bytes
  EXPECT_THAT(LoadError(), HasSubstr(layout_.InertialCsv() + ": no inertial samples"));
  WriteLines(layout_.InertialCsv(), inertial);

  const std::vector<std::string> orientation = ReadLines(layout_.OrientationCsv());
  WriteLines(layout_.OrientationCsv(), {orientation[0]});
  EXPECT_THAT(LoadError(), HasSubstr(layout_.OrientationCsv() + ": no orientation samples"));
  EXPECT_NO_THROW(LoadDataset(layout_.root(), no_inertial));
  WriteLines(layout_.OrientationCsv(), orientation);

  WriteText(layout_.CameraCsv(), "");
  EXPECT_THAT(LoadError(), HasSubstr(layout_.CameraCsv() + ": no camera frames"));
  EXPECT_THAT(ErrorOf([&] { LoadDataset(layout_.root(), no_inertial); }),
              HasSubstr(layout_.CameraCsv()));
}

TEST_F(DatasetErrorTest, SensorYamlValueOfTheWrongType) {
  std::vector<std::string> lines = ReadLines(layout_.InertialYaml());
  bool replaced = false;
  for (std::string& line : lines) {
    if (line.rfind("rate_hz:", 0) == 0) {
      line = "rate_hz: \"fast\"";
      replaced = true;
    }
  }
  ASSERT_TRUE(replaced) << "no rate_hz line in " << layout_.InertialYaml();
  WriteLines(layout_.InertialYaml(), lines);
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.InertialYaml()));
  EXPECT_THAT(message, HasSubstr("'rate_hz'"));
  EXPECT_THAT(message, HasSubstr("expected a number"));
}

TEST_F(DatasetErrorTest, CameraYamlMissingKey) {
  std::vector<std::string> lines = ReadLines(layout_.CameraYaml());
  std::vector<std::string> kept;
  for (const std::string& line : lines) {
    if (line.rfind("intrinsics:", 0) != 0) kept.push_back(line);
  }
  ASSERT_EQ(kept.size() + 1, lines.size());
  WriteLines(layout_.CameraYaml(), kept);
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.CameraYaml()));
  EXPECT_THAT(message, HasSubstr("'intrinsics'"));
}

TEST_F(DatasetErrorTest, OrientationDataWithoutSensorYaml) {
  fs::remove(layout_.OrientationYaml());
  EXPECT_THAT(LoadError(), HasSubstr(layout_.OrientationYaml()));
}

TEST_F(DatasetErrorTest, MarkerEventWithUnknownMarker) {
  WriteLines(layout_.MarkerEventsCsv(), {"#timestamp [ns],marker_id", "5,42"});
  const std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.MarkerEventsCsv()));
  EXPECT_THAT(message, HasSubstr("42"));
}

TEST_F(DatasetErrorTest, MarkerMapWithDuplicateIdOrMisspeltKey) {
  WriteLines(layout_.MarkerMapYaml(), {"%YAML:1.0", "markers:", "  - id: 1", "    x: 0.0",
                                       "    z: 1.0", "  - id: 1", "    x: 2.0", "    z: 3.0"});
  std::string message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.MarkerMapYaml()));
  EXPECT_THAT(message, HasSubstr("markers[1].id"));

  WriteLines(
      layout_.MarkerMapYaml(),
      {"%YAML:1.0", "markers:", "  - id: 1", "    x: 0.0", "    z: 1.0", "  - id: 2", "    x: 2.0",
       "    z: 3.0", "objets:", "  - name: \"box\"", "    position: [0.0, 0.0, 1.0]"});
  message = LoadError();
  EXPECT_THAT(message, HasSubstr(layout_.MarkerMapYaml()));
  EXPECT_THAT(message, HasSubstr("objets"));
}

TEST_F(DatasetErrorTest, GroundTruthRowTruncated) {
  ReplaceLine(layout_.GroundTruthCsv(), 2, "1000000000,0.1,0.2");
  EXPECT_THAT(LoadError(), HasSubstr(layout_.GroundTruthCsv() + ":2:"));
}

}  // namespace
}  // namespace mimic::core
