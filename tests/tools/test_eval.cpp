// mimic_eval: agreement with evo's published figures (../shared/data/README.md), synthetic
// cases with known truth (alignment, NEES, markers, known objects, timing), and bad input
// through the library and through the built binary (exit status 2, no report left behind).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/dataset_writer.h"
#include "core/error.h"
#include "core/markers.h"
#include "core/rotation.h"
#include "core/trajectory.h"
#include "tests/test_data.h"
#include "tools/common/exit_codes.h"
#include "tools/common/json_file.h"
#include "tools/common/run_folder.h"
#include "tools/eval/absolute_error.h"
#include "core/chi_square.h"
#include "tools/eval/consistency.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/relative_error.h"
#include "tools/eval/report_files.h"
#include "tools/eval/trajectory_input.h"
#include "tests/error_of.h"

namespace mimic::tools::eval {
namespace {

using test::ErrorOf;

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using core::ChiSquareCdf;
using core::ChiSquareInterval;
using core::ChiSquareQuantile;
using core::TwoSidedChiSquareInterval;

// A published figure printed with `decimals` decimals: agreement means within half a unit of
// its last digit (evo's fr2 figures have 6 decimals, the KITTI ones 7).
void ExpectPublished(double measured, double published, int decimals, const std::string& what) {
  EXPECT_NEAR(measured, published, 0.5 * std::pow(10.0, -decimals)) << what;
}

// Agreement to `digits` significant digits: within half a unit of the digits-th one.
void ExpectSignificant(double measured, double published, int digits, const std::string& what) {
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(published))));
  EXPECT_NEAR(measured, published, 0.5 * std::pow(10.0, exponent - digits + 1)) << what;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// ---- Agreement with evo ---------------------------------------------------------------------

TEST(EvoAgreement, Fr2DeskApeAfterSe3AlignmentWithinTenMilliseconds) {
  MIMIC_REQUIRE_DATA();
  EvalOptions options;
  options.estimate_file = test::DataPath("evo/fr2_desk_ORB.txt");
  options.reference_file = test::DataPath("evo/fr2_desk_groundtruth.txt");
  options.alignment = core::AlignmentMethod::kSe3;
  options.association.max_difference_ns = 10'000'000;
  const EvalReport report = Evaluate(options);
  ASSERT_TRUE(report.trajectory.has_value());
  EXPECT_EQ(report.trajectory->pairs, 2174u);
  const ErrorStatistics& ape = report.trajectory->ape.translation;
  ExpectPublished(ape.rmse, 0.008119, 6, "rmse");
  ExpectPublished(ape.mean, 0.007492, 6, "mean");
  ExpectPublished(ape.median, 0.007415, 6, "median");
  ExpectPublished(ape.std, 0.003129, 6, "std");
  ExpectPublished(ape.min, 0.000350, 6, "min");
  ExpectPublished(ape.max, 0.024300, 6, "max");
}

TEST(EvoAgreement, Kitti00ApeAndRpeOverTenMetres) {
  MIMIC_REQUIRE_DATA();
  EvalOptions options;
  options.estimate_file = test::DataPath("evo/KITTI_00_ORB.txt");
  options.reference_file = test::DataPath("evo/KITTI_00_gt.txt");
  options.alignment = core::AlignmentMethod::kSe3;
  options.rpe_distances_m = {10.0};
  const EvalReport report = Evaluate(options);
  ASSERT_TRUE(report.trajectory.has_value());
  EXPECT_TRUE(report.trajectory->associated_by_index);
  EXPECT_EQ(report.trajectory->pairs, 4541u);
  const ErrorStatistics& ape = report.trajectory->ape.translation;
  ExpectPublished(ape.rmse, 1.3034497, 7, "APE rmse");
  ExpectPublished(ape.mean, 1.1569971, 7, "APE mean");
  ExpectPublished(ape.median, 1.0656248, 7, "APE median");
  ExpectPublished(ape.std, 0.6002823, 7, "APE std");
  ExpectPublished(ape.min, 0.0693132, 7, "APE min");
  ExpectPublished(ape.max, 3.5879491, 7, "APE max");

  // KITTI has no time: only the path-distance RPE is computed. The RPE goes through the
  // rotations, which mimic orthonormalizes on reading (KITTI prints 9 digits, so they are
  // off by ~1e-7) and evo uses as printed: the figures agree to 6 significant digits, not 7
  // (docs/eval.md). The test asks for 5, as the figures' contract states.
  ASSERT_EQ(report.trajectory->rpe.size(), 1u);
  const RelativeError& rpe = report.trajectory->rpe[0];
  EXPECT_EQ(rpe.pairs.size(), 353u);
  ExpectSignificant(rpe.translation.rmse, 0.2262613, 5, "RPE rmse");
  ExpectSignificant(rpe.translation.mean, 0.1690174, 5, "RPE mean");
  ExpectSignificant(rpe.translation.median, 0.1384843, 5, "RPE median");
  ExpectSignificant(rpe.translation.max, 1.2722091, 5, "RPE max");
}

TEST(EvoAgreement, KittiRpeIsTheSameWithoutAlignment) {
  MIMIC_REQUIRE_DATA();
  // RPE compares motions, which a rigid alignment does not change: "no alignment" as published.
  const core::Trajectory ref = core::ReadKittiTrajectory(test::DataPath("evo/KITTI_00_gt.txt"));
  const core::Trajectory est = core::ReadKittiTrajectory(test::DataPath("evo/KITTI_00_ORB.txt"));
  const RelativeError rpe =
      ComputeRelativeError(ref, est, PairsByPathDistance(est, 10.0), DeltaUnit::kMeters, 10.0);
  EXPECT_EQ(rpe.pairs.size(), 353u);
  ExpectSignificant(rpe.translation.rmse, 0.2262613, 5, "RPE rmse");
}

// ---- Synthetic trajectories with known truth ------------------------------------------------

core::Trajectory Helix(int n) {
  core::Trajectory trajectory;
  for (int i = 0; i < n; ++i) {
    const double s = 0.05 * i;
    core::StampedPose pose;
    pose.t_ns = 1'000'000'000LL + 33'333'333LL * i;
    pose.p_RB = Eigen::Vector3d(std::cos(s), 0.2 * s, std::sin(1.3 * s));
    pose.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(s, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(0.3 * std::sin(s), Eigen::Vector3d::UnitX()));
    trajectory.push_back(pose);
  }
  return trajectory;
}

// The trajectory seen from a frame E, given S_ER (E <- R).
core::Trajectory Transformed(const core::Trajectory& trajectory, const core::Similarity3& S_ER) {
  return core::ApplyAlignment(S_ER, trajectory);
}

TEST(SyntheticAlignment, Sim3AlignmentRecoversAKnownSimilarityExactly) {
  const core::Trajectory reference = Helix(200);
  core::Similarity3 S_ER;
  S_ER.scale = 0.37;
  S_ER.R_RE = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  S_ER.t_RE = Eigen::Vector3d(4.0, -2.0, 0.5);
  const core::Trajectory estimate = Transformed(reference, S_ER);
  const AbsoluteError ape =
      ComputeAbsoluteError(reference, estimate, core::AlignmentMethod::kSim3, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(ape.S_RE.scale, 1.0 / 0.37, 1e-9);
  EXPECT_TRUE(ape.S_RE.R_RE.isApprox(S_ER.R_RE.transpose(), 1e-9));
  EXPECT_LT(ape.translation.max, 1e-9);
  EXPECT_LT(ape.rotation.max, 1e-6);
  // SE(3) cannot undo the scale: the error stays.
  const AbsoluteError se3 =
      ComputeAbsoluteError(reference, estimate, core::AlignmentMethod::kSe3, Eigen::Vector3d::UnitY());
  EXPECT_GT(se3.translation.rmse, 0.1);
}

TEST(SyntheticAlignment, PositionYawRecoversAKnownYawAndTranslation) {
  const core::Trajectory reference = Helix(150);
  core::Similarity3 S_ER;
  S_ER.R_RE = Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  S_ER.t_RE = Eigen::Vector3d(-1.0, 0.4, 3.0);
  const core::Trajectory estimate = Transformed(reference, S_ER);
  const AbsoluteError ape = ComputeAbsoluteError(reference, estimate, core::AlignmentMethod::kPositionYaw,
                                                 Eigen::Vector3d::UnitY());
  EXPECT_DOUBLE_EQ(ape.S_RE.scale, 1.0);
  EXPECT_TRUE(ape.S_RE.R_RE.isApprox(S_ER.R_RE.transpose(), 1e-9));
  EXPECT_LT(ape.translation.max, 1e-9);
  EXPECT_LT(ape.rotation.max, 1e-6);
}

TEST(SyntheticAlignment, NoneLeavesAnOffsetInTheError) {
  const core::Trajectory reference = Helix(50);
  core::Similarity3 shift;
  shift.t_RE = Eigen::Vector3d(0.3, 0.0, -0.4);
  const AbsoluteError ape = ComputeAbsoluteError(reference, Transformed(reference, shift),
                                                 core::AlignmentMethod::kNone, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(ape.translation.rmse, 0.5, 1e-12);
  EXPECT_NEAR(ape.translation.std, 0.0, 1e-12);
}

TEST(RelativeError, TimeDeltaPairsStartAtTheFirstPose) {
  const core::Trajectory trajectory = Helix(100);  // 33.3 ms apart
  const std::vector<IndexPair> pairs = PairsByTimeDelta(trajectory, 1'000'000'000LL);
  ASSERT_FALSE(pairs.empty());
  EXPECT_EQ(pairs[0].first, 0u);
  // 30 frames are 999.99999 ms: the first pose at least 1 s after the start is the 31st.
  EXPECT_EQ(pairs[0].second, 31u);
  const RelativeError rpe = ComputeRelativeError(trajectory, trajectory, pairs, DeltaUnit::kSeconds, 1.0);
  EXPECT_LT(rpe.translation.max, 1e-12);
}

TEST(GroundTruth, BodyPosesConvertToTheInterfaceThroughTheCameraExtrinsics) {
  core::StampedPose body;
  body.t_ns = 5;
  body.p_RB = Eigen::Vector3d(1.0, 2.0, 3.0);
  body.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
  T_BC.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  const core::Trajectory interface_poses = InterfacePosesFromBody({body}, T_BC);
  ASSERT_EQ(interface_poses.size(), 1u);
  EXPECT_EQ(interface_poses[0].t_ns, 5);
  // The camera sits 0.1 m along the body's x, which the body's yaw turns onto +y.
  EXPECT_TRUE(interface_poses[0].p_RB.isApprox(Eigen::Vector3d(1.0, 2.1, 3.0), 1e-12));
  // I shares C's optical axis with x and y flipped: R_RI = R_RB R_BC diag(-1, -1, 1).
  const Eigen::Matrix3d R_expected =
      body.q_RB.toRotationMatrix() * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  EXPECT_TRUE(interface_poses[0].q_RB.toRotationMatrix().isApprox(R_expected, 1e-12));
}

// ---- Chi-square and NEES --------------------------------------------------------------------

TEST(ChiSquare, QuantilesMatchTables) {
  const ChiSquareInterval three = TwoSidedChiSquareInterval(3.0, 0.95);
  EXPECT_NEAR(three.lower, 0.215795, 1e-6);
  EXPECT_NEAR(three.upper, 9.348404, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1.0), 3.841459, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 2.0), 5.991465, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 10.0), 20.483177, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 100.0), 99.334129, 1e-5);
  EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(0.3, 6.0), 6.0), 0.3, 1e-12);
  EXPECT_THROW(ChiSquareQuantile(1.0, 3.0), core::Error);
}

TEST(Consistency, NeesOfSamplesDrawnFromTheStatedCovarianceAveragesThree) {
  const int n = 4000;
  const core::Trajectory reference = Helix(n);
  std::mt19937 rng(12345);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix3d A;  // position: P = A A^T, correlated
  A << 0.10, 0.00, 0.00, 0.03, 0.20, 0.00, -0.02, 0.05, 0.05;
  Eigen::Matrix3d B;  // orientation [rad]
  B << 0.02, 0.00, 0.00, 0.01, 0.01, 0.00, 0.00, -0.004, 0.03;
  core::Trajectory estimate;
  std::vector<PoseCovariance> covariances;
  for (const core::StampedPose& truth : reference) {
    const Eigen::Vector3d z_p(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d z_q(normal(rng), normal(rng), normal(rng));
    core::StampedPose est = truth;
    est.p_RB = truth.p_RB - A * z_p;  // e = p_true - p_est ~ N(0, A A^T)
    // q_true = q(dθ) ⊗ q_est, dθ ~ N(0, B B^T).
    est.q_RB = core::QuatFromRotationVector(B * z_q).conjugate() * truth.q_RB;
    estimate.push_back(est);
    PoseCovariance row;
    row.t_ns = truth.t_ns;
    row.P_p_W_m2 = A * A.transpose();
    row.P_theta_W_rad2 = B * B.transpose();
    covariances.push_back(row);
  }
  const ConsistencyResult result =
      ComputeConsistency(reference, estimate, covariances, core::Similarity3{}, ConsistencyOptions{});
  ASSERT_EQ(result.samples.size(), static_cast<std::size_t>(n));
  // The mean of n chi-square(3) values has std sqrt(6/n) = 0.04.
  EXPECT_NEAR(result.position.mean, 3.0, 0.2);
  EXPECT_NEAR(result.orientation.mean, 3.0, 0.2);
  EXPECT_NEAR(result.position_fraction_inside, 0.95, 0.015);
  EXPECT_NEAR(result.orientation_fraction_inside, 0.95, 0.015);
  EXPECT_NEAR(result.bounds.lower, 0.2158, 1e-4);
  EXPECT_NEAR(result.bounds.upper, 9.3484, 1e-4);

  // A covariance ten times too small shows up as a NEES ten times too large.
  for (PoseCovariance& row : covariances) row.P_p_W_m2 /= 10.0;
  const ConsistencyResult overconfident =
      ComputeConsistency(reference, estimate, covariances, core::Similarity3{}, ConsistencyOptions{});
  EXPECT_NEAR(overconfident.position.mean, 30.0, 2.0);
}

TEST(Consistency, SingularCovariancesAreCountedNotUsed) {
  const core::Trajectory reference = Helix(3);
  std::vector<PoseCovariance> covariances(3);
  for (std::size_t i = 0; i < 3; ++i) {
    covariances[i].t_ns = reference[i].t_ns;
    covariances[i].P_p_W_m2 = Eigen::Matrix3d::Identity();
    covariances[i].P_theta_W_rad2 = Eigen::Matrix3d::Identity();
  }
  covariances[1].P_p_W_m2 = Eigen::Matrix3d::Zero();
  const ConsistencyResult result =
      ComputeConsistency(reference, reference, covariances, core::Similarity3{}, ConsistencyOptions{});
  EXPECT_EQ(result.samples.size(), 2u);
  EXPECT_EQ(result.skipped_singular, 1u);
}

// ---- A synthetic run folder against a synthetic dataset --------------------------------------

constexpr int kFrames = 90;
constexpr core::Timestamp_ns kStart_ns = 2'000'000'000LL;
constexpr core::Timestamp_ns kFramePeriod_ns = 33'333'333LL;
constexpr int kImageWidth = 16;
constexpr int kImageHeight = 12;

core::StampedPose TruePose(int frame) {
  const double s = 0.04 * frame;
  core::StampedPose pose;
  pose.t_ns = kStart_ns + kFramePeriod_ns * frame;
  pose.p_RB = Eigen::Vector3d(-std::sin(s), 0.02 * std::cos(3 * s), -0.8 * s);
  pose.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * s, Eigen::Vector3d::UnitY()));
  return pose;
}

struct MarkerCase {
  int frame;
  int marker_id;
  Eigen::Vector2d offset_xz_m;  // estimated - true, (x^W, z^W)
};
const MarkerCase kMarkerCases[] = {
    {20, 1, Eigen::Vector2d(-0.04, -0.08)},
    {50, 2, Eigen::Vector2d(-0.10, -0.11)},
    {80, 3, Eigen::Vector2d(-0.36, -0.11)},
};

void WriteSyntheticDataset(const std::string& dir) {
  core::DatasetWriter writer(dir);
  core::CameraCalibration camera;
  camera.width_px = kImageWidth;
  camera.height_px = kImageHeight;
  camera.fu_px = camera.fv_px = 20.0;
  camera.cu_px = kImageWidth / 2.0;
  camera.cv_px = kImageHeight / 2.0;
  camera.rate_hz = 30.0;
  writer.SetCameraCalibration(camera);
  core::InertialCalibration inertial;
  inertial.rate_hz = 200.0;
  inertial.gyroscope_noise_density = 1e-4;
  inertial.gyroscope_random_walk = 1e-5;
  inertial.accelerometer_noise_density = 1e-3;
  inertial.accelerometer_random_walk = 1e-3;
  writer.SetInertialCalibration(inertial);

  core::MarkerMap markers;
  for (const MarkerCase& c : kMarkerCases) {
    const core::StampedPose truth = TruePose(c.frame);
    markers.floor_markers.push_back({c.marker_id, truth.p_RB.x(), truth.p_RB.z()});
  }
  markers.objects.push_back({"box_corner", Eigen::Vector3d(0.0, -1.45, 1.0)});
  markers.objects.push_back({"lamp", Eigen::Vector3d(2.0, 0.5, 3.0)});
  markers.objects.push_back({"far_away", Eigen::Vector3d(50.0, 0.0, 50.0)});
  writer.SetMarkers(markers);

  const cv::Mat image(kImageHeight, kImageWidth, CV_8UC1, cv::Scalar(128));
  for (int k = 0; k < kFrames; ++k) {
    writer.AddCameraFrame(kStart_ns + kFramePeriod_ns * k, image);
    core::InertialSample imu;
    imu.t_ns = kStart_ns + kFramePeriod_ns * k;
    imu.f_S_mps2 = Eigen::Vector3d(0.0, 9.81, 0.0);
    writer.AddInertial(imu);
    core::EurocGroundTruthSample gt;
    gt.pose = TruePose(k);
    writer.AddGroundTruth(gt);
  }
  // The user steps on each marker 7 ms after the frame (the nearest frame is still that one).
  for (const MarkerCase& c : kMarkerCases) {
    writer.AddMarkerEvent({kStart_ns + kFramePeriod_ns * c.frame + 7'000'000, c.marker_id});
  }
  writer.Finish();
}

RunFolder SyntheticRun() {
  RunFolder run;
  for (int k = 0; k < kFrames; ++k) {
    core::StampedPose pose = TruePose(k);
    for (const MarkerCase& c : kMarkerCases) {
      if (c.frame == k) {
        pose.p_RB.x() += c.offset_xz_m.x();
        pose.p_RB.z() += c.offset_xz_m.y();
      }
    }
    run.trajectory.push_back(pose);
    PoseCovariance covariance;
    covariance.t_ns = pose.t_ns;
    covariance.P_p_W_m2 = 0.01 * Eigen::Matrix3d::Identity();
    covariance.P_theta_W_rad2 = 1e-4 * Eigen::Matrix3d::Identity();
    if (!run.pose_covariance) run.pose_covariance.emplace();
    run.pose_covariance->push_back(covariance);

    FrameTiming timing;
    timing.frame = k;
    timing.t_ns = pose.t_ns;
    timing.features_in_map = 4 + k / 3;  // 4 .. 33
    timing.features_measured = 4;
    timing.stage_ms = {1.0, 2.0 + 0.01 * k};
    timing.total_ms = 30.0 + 0.5 * timing.features_in_map;
    run.timing.frames.push_back(timing);
  }
  run.timing.stage_names = {"predict", "update"};

  // The four known corners, the paper's box-corner feature (Fig. 6: initialized at
  // (-0.01, -1.66, 1.41) in frame 382, estimated at (-0.07, -1.50, 1.06)), a feature tagged
  // "lamp", and a distractor.
  const double corners[4][2] = {{0.105, 0.07425}, {-0.105, 0.07425}, {0.105, -0.07425}, {-0.105, -0.07425}};
  for (int i = 0; i < 4; ++i) {
    MapFeature known;
    known.id = i;
    known.known = true;
    known.p_W_m = known.p_W_at_promotion_m = Eigen::Vector3d(corners[i][0], corners[i][1], 0.0);
    run.map.push_back(known);
  }
  MapFeature box;
  box.id = 17;
  box.first_frame = 350;
  box.promoted_frame = 382;
  box.p_W_at_promotion_m = Eigen::Vector3d(-0.01, -1.66, 1.41);
  box.p_W_m = Eigen::Vector3d(-0.07, -1.50, 1.06);
  box.P_p_W_m2 = Eigen::Vector3d(0.0004, 0.0009, 0.0036).asDiagonal();
  run.map.push_back(box);
  MapFeature distractor = box;
  distractor.id = 18;
  distractor.p_W_m = Eigen::Vector3d(0.3, -1.3, 1.3);
  run.map.push_back(distractor);
  MapFeature lamp = box;
  lamp.id = 40;
  lamp.tag = "lamp";
  lamp.promoted_frame = 500;
  lamp.p_W_at_promotion_m = Eigen::Vector3d(2.0, 0.5, 3.5);
  lamp.p_W_m = Eigen::Vector3d(2.0, 0.5, 3.1);
  run.map.push_back(lamp);
  run.tracks.push_back({10, kStart_ns + 10 * kFramePeriod_ns, 17, 120.25, 80.5, TrackStatus::kMatched});
  run.tracks.push_back({10, kStart_ns + 10 * kFramePeriod_ns, 18, 300.0, -4.0, TrackStatus::kFailed});
  run.tracks.push_back({10, kStart_ns + 10 * kFramePeriod_ns, 40, std::nan(""), std::nan(""),
                        TrackStatus::kNotTried});
  run.commands.push_back({kStart_ns, robot::RobotCommand::MoveTo(0.2, -0.8, 0.3), true, true,
                          robot::DecisionReason::kMovedLongitudinal});
  run.commands.push_back({kStart_ns + kFramePeriod_ns, robot::RobotCommand::Head(0.1, -0.05), true,
                          false, robot::DecisionReason::kRateLimit});
  run.summary.text = {{"dataset", "synthetic"}};
  run.summary.numbers = {{"frames", kFrames}};
  return run;
}

class SyntheticRunTest : public ::testing::Test {
 protected:
  SyntheticRunTest() : dir_("eval_synthetic_run") {
    WriteSyntheticDataset(DatasetDir());
    WriteRunFolder(RunDir(), SyntheticRun());
  }
  std::string DatasetDir() const { return dir_.Join("dataset"); }
  std::string RunDir() const { return dir_.Join("run"); }
  EvalOptions RunOptions() const {
    EvalOptions options;
    options.run_dir = RunDir();
    options.dataset_dir = DatasetDir();
    return options;
  }
  test::ScopedTempDir dir_;
};

TEST_F(SyntheticRunTest, RunFolderRoundTrips) {
  const RunFolder written = SyntheticRun();
  const RunFolder read = ReadRunFolder(RunDir());
  ASSERT_EQ(read.trajectory.size(), written.trajectory.size());
  EXPECT_EQ(read.trajectory[5].p_RB, written.trajectory[5].p_RB);
  ASSERT_EQ(read.map.size(), written.map.size());
  EXPECT_EQ(read.map[4].id, 17);
  EXPECT_EQ(read.map[4].promoted_frame, 382);
  EXPECT_EQ(read.map[4].p_W_at_promotion_m, written.map[4].p_W_at_promotion_m);
  EXPECT_EQ(read.map[4].P_p_W_m2, written.map[4].P_p_W_m2);
  EXPECT_TRUE(read.map[0].known);
  EXPECT_EQ(read.map[6].tag, "lamp");
  EXPECT_EQ(read.timing.stage_names, written.timing.stage_names);
  ASSERT_EQ(read.timing.frames.size(), written.timing.frames.size());
  EXPECT_EQ(read.timing.frames[10].stage_ms, written.timing.frames[10].stage_ms);
  ASSERT_TRUE(read.pose_covariance.has_value());
  EXPECT_EQ(read.pose_covariance->at(3).P_theta_W_rad2, written.pose_covariance->at(3).P_theta_W_rad2);
  ASSERT_EQ(read.tracks.size(), 3u);
  EXPECT_EQ(read.tracks[0].u_px, 120.25);
  EXPECT_EQ(read.tracks[1].status, TrackStatus::kFailed);
  EXPECT_TRUE(std::isnan(read.tracks[2].u_px));
  EXPECT_EQ(read.tracks[2].status, TrackStatus::kNotTried);
  ASSERT_EQ(read.commands.size(), 2u);
  EXPECT_EQ(read.commands[0].command.kind, robot::CommandKind::kMove);
  EXPECT_TRUE(read.commands[0].sent);
  EXPECT_EQ(read.commands[0].command.y_m, -0.8);
  EXPECT_EQ(read.commands[1].command.tilt_rad, -0.05);
  EXPECT_FALSE(read.commands[1].sent);
  EXPECT_EQ(read.commands[1].reason, robot::DecisionReason::kRateLimit);
}

TEST_F(SyntheticRunTest, RunFolderFilesRejectBadRows) {
  const RunFolderLayout layout(RunDir());
  WriteText(layout.Timing(), "#frame,timestamp [ns],features_in_map,features_measured,total_ms\n0,1,4,4\n");
  EXPECT_THAT(ErrorOf([&] { ReadTimingCsv(layout.Timing()); }),
              AllOf(HasSubstr(layout.Timing() + ":2:"), HasSubstr("expected 5")));
  WriteText(layout.Timing(), "#frame,stamp,features_in_map,features_measured,total_ms\n");
  EXPECT_THAT(ErrorOf([&] { ReadTimingCsv(layout.Timing()); }),
              AllOf(HasSubstr(layout.Timing() + ":1:"), HasSubstr("timestamp [ns]")));
  WriteText(layout.Map(), "#...\n1,0,0,0,1,2,0,0,1,0,0,0,1,0,5,6,0,0,0,\n");
  EXPECT_THAT(ErrorOf([&] { ReadMapCsv(layout.Map()); }),
              AllOf(HasSubstr(layout.Map() + ":2:"), HasSubstr("not symmetric")));
  WriteText(layout.Map(), "#...\n1,0,0,0,1,0,0,0,1,0,0,0,1,0,5,4,0,0,0,\n");
  EXPECT_THAT(ErrorOf([&] { ReadMapCsv(layout.Map()); }), HasSubstr("before first_frame"));
  WriteText(layout.Tracks(), "#...\n1,2,3,4,5,lost\n");
  EXPECT_THAT(ErrorOf([&] { ReadTracksCsv(layout.Tracks()); }),
              AllOf(HasSubstr(layout.Tracks() + ":2:"), HasSubstr("lost")));
}

TEST_F(SyntheticRunTest, MarkerTableGivesTheKnownOffsets) {
  const EvalReport report = Evaluate(RunOptions());
  EXPECT_EQ(report.alignment, core::AlignmentMethod::kNone);  // the run's default
  ASSERT_TRUE(report.markers.has_value());
  ASSERT_EQ(report.markers->rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const MarkerRow& row = report.markers->rows[i];
    const MarkerCase& c = kMarkerCases[i];
    ASSERT_TRUE(row.has_estimate);
    EXPECT_EQ(row.frame, c.frame);
    EXPECT_EQ(row.marker_id, c.marker_id);
    EXPECT_NEAR(row.error_xz_m.x(), c.offset_xz_m.x(), 1e-12);
    EXPECT_NEAR(row.error_xz_m.y(), c.offset_xz_m.y(), 1e-12);
    EXPECT_NEAR(row.horizontal_error_m, c.offset_xz_m.norm(), 1e-12);
  }
  // The trajectory equals the truth except at the three marker frames.
  ASSERT_TRUE(report.trajectory.has_value());
  EXPECT_EQ(report.trajectory->pairs, static_cast<std::size_t>(kFrames));
  EXPECT_NEAR(report.trajectory->ape.translation.max, kMarkerCases[2].offset_xz_m.norm(), 1e-12);
  EXPECT_NEAR(report.trajectory->ape.translation.median, 0.0, 1e-12);
}

TEST_F(SyntheticRunTest, KnownObjectsAndTimingAndConsistency) {
  const EvalReport report = Evaluate(RunOptions());
  ASSERT_TRUE(report.known_objects.has_value());
  ASSERT_EQ(report.known_objects->size(), 3u);
  const KnownObjectRow& box = report.known_objects->at(0);
  EXPECT_EQ(box.match, ObjectMatch::kNearest);
  EXPECT_EQ(box.feature_id, 17);  // not the distractor, not a known corner
  EXPECT_EQ(box.promoted_frame, 382);
  EXPECT_NEAR(box.error_at_promotion_m, std::sqrt(0.01 * 0.01 + 0.21 * 0.21 + 0.41 * 0.41), 1e-12);
  EXPECT_NEAR(box.error_final_m, std::sqrt(0.07 * 0.07 + 0.05 * 0.05 + 0.06 * 0.06), 1e-12);
  EXPECT_NEAR(box.final_sigma_m, 0.07, 1e-12);
  const KnownObjectRow& lamp = report.known_objects->at(1);
  EXPECT_EQ(lamp.match, ObjectMatch::kTag);
  EXPECT_EQ(lamp.feature_id, 40);
  EXPECT_NEAR(lamp.error_final_m, 0.1, 1e-12);
  EXPECT_EQ(report.known_objects->at(2).match, ObjectMatch::kNone);

  ASSERT_TRUE(report.timing.has_value());
  EXPECT_TRUE(report.timing->has_fit);
  EXPECT_NEAR(report.timing->fit_intercept_ms, 30.0, 1e-9);
  EXPECT_NEAR(report.timing->fit_slope_ms_per_feature, 0.5, 1e-9);
  ASSERT_FALSE(report.timing->bins.empty());
  EXPECT_EQ(report.timing->bins.front().min_features, 0);  // bin 0-4 holds the 4-feature frames
  EXPECT_EQ(report.timing->bins.front().frames, 3u);
  EXPECT_NEAR(report.timing->bins.front().total_ms.mean, 32.0, 1e-12);
  EXPECT_NEAR(report.timing->mean_stage_ms[0], 1.0, 1e-12);

  ASSERT_TRUE(report.consistency.has_value());
  EXPECT_EQ(report.consistency->samples.size(), static_cast<std::size_t>(kFrames));
  // Zero error everywhere but at the markers: NEES 0 at 87 frames, below the lower bound; at
  // the markers 0.8, 2.21 (inside) and 14.17 (above).
  EXPECT_NEAR(report.consistency->position_fraction_inside, 2.0 / kFrames, 1e-12);
  EXPECT_NEAR(report.consistency->position.max, (0.36 * 0.36 + 0.11 * 0.11) / 0.01, 1e-9);
}

TEST_F(SyntheticRunTest, WritesTheWholeReport) {
  const EvalReport report = Evaluate(RunOptions());
  const std::string out = dir_.Join("report");
  WriteReport(report, out);
  for (const char* file : {"report.json", "report.md", "trajectory_topdown.png",
                           "error_over_time.png", "nees_over_time.png", "timing_vs_map_size.png"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / file)) << file;
  }
  std::ifstream md((fs::path(out) / "report.md").string());
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("Table II"));
  EXPECT_THAT(text.str(), HasSubstr("| 50 | 2 |"));
  // report.json, read back by a JSON reader: the figures checked above against their truth.
  std::ifstream json_file((fs::path(out) / "report.json").string());
  const Json json = Json::parse(json_file);
  EXPECT_EQ(json["tool"], "mimic_eval");
  EXPECT_NEAR(json["timing"]["fit"]["intercept_ms"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(json["timing"]["fit"]["slope_ms_per_feature"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(json["timing"]["bins"][0]["frames"], 3);
  EXPECT_NEAR(json["timing"]["bins"][0]["total_ms"]["mean"].get<double>(), 32.0, 1e-12);
  EXPECT_NEAR(json["consistency"]["position_fraction_inside"].get<double>(), 2.0 / kFrames, 1e-12);
  EXPECT_EQ(json["consistency"]["per_frame"]["t_s"].size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(json["consistency"]["per_frame"]["t_s"][0], 0);
  EXPECT_EQ(json["known_objects"][2]["match"], ObjectMatchName(ObjectMatch::kNone));
  EXPECT_FALSE(json["known_objects"][2].contains("feature_id"));  // only for a match
  EXPECT_EQ(json["alignment"]["R_RE"], Json::parse("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]"));  // none
  // Writing again replaces the report; nothing is left beside it.
  WriteReport(report, out);
  std::size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(dir_.path())) {
    (void)entry;
    ++entries;
  }
  EXPECT_EQ(entries, 3u);  // dataset, run, report
}

TEST_F(SyntheticRunTest, MissingRunFileIsNamed) {
  fs::remove(fs::path(RunDir()) / "map.csv");
  EXPECT_THAT(ErrorOf([&] { Evaluate(RunOptions()); }), HasSubstr("map.csv"));
}

TEST_F(SyntheticRunTest, AlignmentWithoutGroundTruthIsAnError) {
  fs::remove(fs::path(DatasetDir()) / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  EvalOptions options = RunOptions();
  const EvalReport report = Evaluate(options);  // markers still work without ground truth
  EXPECT_FALSE(report.trajectory.has_value());
  EXPECT_TRUE(report.markers.has_value());
  options.alignment = core::AlignmentMethod::kSe3;
  EXPECT_THAT(ErrorOf([&] { Evaluate(options); }), HasSubstr("--align"));
}

// ---- Bad input through the library ----------------------------------------------------------

class BadInputTest : public ::testing::Test {
 protected:
  BadInputTest() : dir_("eval_bad_input") {
    std::ostringstream tum, tum_late, kitti, kitti_short;
    for (int i = 0; i < 10; ++i) {
      tum << 100 + i << ".5 " << 0.1 * i << " " << std::sin(i) << " " << std::cos(i) << " 0 0 0 1\n";
      tum_late << 900 + i << ".5 " << 0.1 * i << " 0 " << i << " 0 0 0 1\n";
      kitti << "1 0 0 " << i << " 0 1 0 " << std::sin(i) << " 0 0 1 " << std::cos(i) << "\n";
      if (i < 9) kitti_short << "1 0 0 " << i << " 0 1 0 0 0 0 1 0\n";
    }
    WriteText(Path("a.tum"), tum.str());
    WriteText(Path("late.tum"), tum_late.str());
    WriteText(Path("a.kitti"), kitti.str());
    WriteText(Path("short.kitti"), kitti_short.str());
    WriteText(Path("weird.txt"), "1 2 3 4 5\n");
  }
  std::string Path(const std::string& name) const { return dir_.Join(name); }
  EvalOptions Files(const std::string& estimate, const std::string& reference) const {
    EvalOptions options;
    options.estimate_file = Path(estimate);
    options.reference_file = Path(reference);
    return options;
  }
  test::ScopedTempDir dir_;
};

TEST_F(BadInputTest, FormatsThatDoNotMatch) {
  EXPECT_THAT(ErrorOf([&] { Evaluate(Files("a.kitti", "a.tum")); }), HasSubstr("formats do not match"));
  EXPECT_THAT(ErrorOf([&] { Evaluate(Files("short.kitti", "a.kitti")); }),
              AllOf(HasSubstr("short.kitti"), HasSubstr("9 poses")));
  EvalOptions named = Files("a.kitti", "a.tum");
  named.estimate_format = TrajectoryFormat::kTum;  // a KITTI file read as TUM: 12 fields, not 8
  EXPECT_THAT(ErrorOf([&] { Evaluate(named); }), AllOf(HasSubstr("a.kitti:1:"), HasSubstr("expected 8")));
  EXPECT_THAT(ErrorOf([&] { Evaluate(Files("weird.txt", "a.tum")); }),
              AllOf(HasSubstr("weird.txt:1:"), HasSubstr("5 whitespace-separated")));
}

TEST_F(BadInputTest, NoOverlappingTimestamps) {
  EXPECT_THAT(ErrorOf([&] { Evaluate(Files("late.tum", "a.tum")); }),
              AllOf(HasSubstr("no overlapping timestamps"), HasSubstr("late.tum"),
                    HasSubstr("--max_time_difference_s")));
}

TEST_F(BadInputTest, MissingFilesAndModes) {
  EXPECT_THAT(ErrorOf([&] { Evaluate(Files("absent.tum", "a.tum")); }), HasSubstr("absent.tum"));
  EvalOptions both = Files("a.tum", "a.tum");
  both.run_dir = Path("run");
  EXPECT_THAT(ErrorOf([&] { Evaluate(both); }), HasSubstr("either"));
  EvalOptions only_estimate;
  only_estimate.estimate_file = Path("a.tum");
  EXPECT_THAT(ErrorOf([&] { Evaluate(only_estimate); }), HasSubstr("--reference"));
  EvalOptions run;
  run.run_dir = Path("no_such_run");
  run.dataset_dir = Path("no_such_dataset");
  EXPECT_THAT(ErrorOf([&] { Evaluate(run); }), HasSubstr("no_such_run"));
}

TEST_F(BadInputTest, DetectsFormats) {
  EXPECT_EQ(DetectTrajectoryFormat(Path("a.tum")), TrajectoryFormat::kTum);
  EXPECT_EQ(DetectTrajectoryFormat(Path("a.kitti")), TrajectoryFormat::kKitti);
  WriteText(Path("gt.csv"), "#timestamp,...\n1,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_EQ(DetectTrajectoryFormat(Path("gt.csv")), TrajectoryFormat::kEuroc);
  WriteText(Path("empty.txt"), "# nothing\n");
  EXPECT_THAT(ErrorOf([&] { DetectTrajectoryFormat(Path("empty.txt")); }), HasSubstr("no data row"));
}

// ---- The binary: exit status 2 and no report left behind -------------------------------------

// build/tests/tools_test_eval -> build/bin/mimic_eval.
std::string EvalBinary() {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  return (self.parent_path().parent_path() / "bin" / "mimic_eval").string();
}

int RunEval(const std::string& arguments) {
  const std::string command = EvalBinary() + " " + arguments + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t EntriesIn(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++n;
  }
  return n;
}

TEST_F(BadInputTest, BinaryExitsWithTwoAndLeavesNoReport) {
  ASSERT_TRUE(fs::is_regular_file(EvalBinary())) << "build mimic_eval first: " << EvalBinary();
  const std::string out = Path("report");
  const std::size_t before = EntriesIn(dir_.path());
  const std::string files = " --estimate " + Path("a.tum") + " --reference " + Path("a.tum");
  EXPECT_EQ(RunEval(files), kExitBadInput);  // no --out
  EXPECT_EQ(RunEval(files + " --out " + out + " --no_such_flag=1"), kExitBadInput);
  EXPECT_EQ(RunEval(files + " --out " + out + " --max_time_difference_s=abc"), kExitBadInput);
  EXPECT_EQ(RunEval(files + " --out " + out + " --align=affine"), kExitBadInput);
  EXPECT_EQ(RunEval(files + " --out " + out + " --rpe_distances_m=1,,2"), kExitBadInput);
  EXPECT_EQ(RunEval(" --estimate " + Path("late.tum") + " --reference " + Path("a.tum") + " --out " + out),
            kExitBadInput);
  EXPECT_EQ(RunEval(" --estimate " + Path("a.kitti") + " --reference " + Path("a.tum") + " --out " + out),
            kExitBadInput);
  EXPECT_EQ(RunEval(" --run " + Path("no_run") + " --dataset " + Path("no_dataset") + " --out " + out),
            kExitBadInput);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(EntriesIn(dir_.path()), before);  // no temporary folder left either

  EXPECT_EQ(RunEval(" --estimate " + Path("a.tum") + " --reference " + Path("a.tum") + " --out " + out),
            kExitOk);
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "report.md"));
}

TEST_F(SyntheticRunTest, BinaryRunMissingFileExitsWithTwo) {
  ASSERT_TRUE(fs::is_regular_file(EvalBinary())) << "build mimic_eval first: " << EvalBinary();
  const std::string out = dir_.Join("report");
  const std::string args = " --run " + RunDir() + " --dataset " + DatasetDir() + " --out " + out;
  EXPECT_EQ(RunEval(args), kExitOk);
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "trajectory_topdown.png"));
  fs::remove_all(out);
  fs::remove(fs::path(RunDir()) / "timing.csv");
  EXPECT_EQ(RunEval(args), kExitBadInput);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace mimic::tools::eval
