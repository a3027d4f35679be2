// Trajectory files: TUM, KITTI and EuRoC ground truth, read from the recorded data and from
// hand-made bad files; the TUM writer's exact round trip.

#include "core/trajectory.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "core/error.h"
#include "tests/test_data.h"
#include "tests/error_of.h"

namespace mimic::core {
namespace {

using test::ErrorOf;

using ::testing::HasSubstr;

constexpr double kUnitNormTolerance = 1e-12;
constexpr double kOrthonormalTolerance = 1e-12;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

void ExpectUnitQuaternions(const Trajectory& trajectory) {
  for (const StampedPose& pose : trajectory) {
    ASSERT_NEAR(pose.q_RB.norm(), 1.0, kUnitNormTolerance);
  }
}

TEST(TumTrajectory, ReadsTheEvoOrbEstimate) {
  MIMIC_REQUIRE_DATA();
  const Trajectory trajectory = ReadTumTrajectory(test::DataPath("evo/fr2_desk_ORB.txt"));
  ASSERT_EQ(trajectory.size(), 2893u);
  // First row: "1311868164.363181 0 0 0 0 0 0 1", stamp exact to the nanosecond.
  EXPECT_EQ(trajectory.front().t_ns, 1311868164363181000LL);
  EXPECT_TRUE(trajectory.front().p_RB.isZero());
  EXPECT_DOUBLE_EQ(trajectory.front().q_RB.w(), 1.0);
  // Second row: "1311868164.399026 -0.000501930 0.001013860 -0.002009786 ...".
  EXPECT_EQ(trajectory[1].t_ns, 1311868164399026000LL);
  EXPECT_DOUBLE_EQ(trajectory[1].p_RB.x(), -0.000501930);
  EXPECT_DOUBLE_EQ(trajectory[1].p_RB.z(), -0.002009786);
  ExpectUnitQuaternions(trajectory);
}

TEST(TumTrajectory, ReadsTheEvoGroundTruthSkippingItsComments) {
  MIMIC_REQUIRE_DATA();
  const Trajectory fr2 = ReadTumTrajectory(test::DataPath("evo/fr2_desk_groundtruth.txt"));
  ASSERT_EQ(fr2.size(), 20957u);  // 20960 lines, 3 of them comments
  // "1311868163.8697 -0.1357 -1.4217 1.4764 0.6453 -0.5498 0.3363 -0.4101" (x y z w order).
  EXPECT_EQ(fr2.front().t_ns, 1311868163869700000LL);
  EXPECT_DOUBLE_EQ(fr2.front().p_RB.y(), -1.4217);
  const Eigen::Vector4d q(0.6453, -0.5498, 0.3363, -0.4101);
  EXPECT_NEAR(fr2.front().q_RB.x(), q(0) / q.norm(), 1e-15);
  EXPECT_NEAR(fr2.front().q_RB.w(), q(3) / q.norm(), 1e-15);
  ExpectUnitQuaternions(fr2);

  EXPECT_EQ(ReadTumTrajectory(test::DataPath("evo/freiburg1_xyz-groundtruth.txt")).size(), 3000u);
  EXPECT_EQ(ReadTumTrajectory(test::DataPath("evo/freiburg1_xyz-ORB_kf_mono.txt")).size(), 32u);
}

TEST(KittiTrajectory, ReadsTheEvoFilesWithOrthonormalRotations) {
  MIMIC_REQUIRE_DATA();
  const Trajectory gt = ReadKittiTrajectory(test::DataPath("evo/KITTI_00_gt.txt"));
  const Trajectory orb = ReadKittiTrajectory(test::DataPath("evo/KITTI_00_ORB.txt"), 100);
  ASSERT_EQ(gt.size(), 4541u);
  ASSERT_EQ(orb.size(), 4541u);
  EXPECT_EQ(orb[0].t_ns, 0);
  EXPECT_EQ(orb[7].t_ns, 700);  // index * period
  // Last ground-truth row: translation (-5.583931, -3.562758, 96.96153).
  EXPECT_DOUBLE_EQ(gt.back().p_RB.x(), -5.583931);
  EXPECT_DOUBLE_EQ(gt.back().p_RB.z(), 96.96153);
  for (const StampedPose& pose : gt) {
    const Eigen::Matrix3d R = pose.q_RB.toRotationMatrix();
    ASSERT_TRUE((R.transpose() * R).isIdentity(kOrthonormalTolerance));
  }
  // The rotation is the orthonormalized 3x3 block: close to the row's numbers.
  const Eigen::Matrix3d R_last = gt.back().q_RB.toRotationMatrix();
  EXPECT_NEAR(R_last(0, 0), 9.989093e-01, 1e-6);
  EXPECT_NEAR(R_last(0, 2), -4.575093e-02, 1e-6);
  EXPECT_NEAR(R_last(2, 1), 1.502136e-02, 1e-6);
}

TEST(EurocGroundTruth, ReadsAllSeventeenColumns) {
  MIMIC_REQUIRE_DATA();
  const std::vector<EurocGroundTruthSample> samples = ReadEurocGroundTruth(
      test::DataPath("euroc_v1_02_imu_gt/mav0/state_groundtruth_estimate0/data.csv"));
  ASSERT_EQ(samples.size(), 3340u);
  // "1403715524922140000,0.515292,1.996597,0.971028,0.161869,0.790012,-0.205215,0.554587,
  //  -0.006748,-0.01478,-0.00455,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086"
  const EurocGroundTruthSample& first = samples.front();
  EXPECT_EQ(first.pose.t_ns, 1403715524922140000LL);
  EXPECT_DOUBLE_EQ(first.pose.p_RB.y(), 1.996597);
  const Eigen::Vector4d q_wxyz(0.161869, 0.790012, -0.205215, 0.554587);
  EXPECT_NEAR(first.pose.q_RB.w(), q_wxyz(0) / q_wxyz.norm(), 1e-15);
  EXPECT_NEAR(first.pose.q_RB.z(), q_wxyz(3) / q_wxyz.norm(), 1e-15);
  EXPECT_DOUBLE_EQ(first.v_RB_mps.y(), -0.01478);
  EXPECT_DOUBLE_EQ(first.gyro_bias_radps.z(), 0.075806);
  EXPECT_DOUBLE_EQ(first.accel_bias_mps2.x(), -0.013337);
  const Trajectory poses = PosesOf(samples);
  ASSERT_EQ(poses.size(), samples.size());
  EXPECT_EQ(poses.back().t_ns, samples.back().pose.t_ns);

  EXPECT_EQ(ReadEurocGroundTruth(test::DataPath(
                "euroc_v1_01_micro/mav0/state_groundtruth_estimate0/data.csv"))
                .size(),
            2895u);
}

TEST(TumTrajectory, WriteThenReadIsExact) {
  test::ScopedTempDir dir("tum_round_trip");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-100.0, 100.0);
  Trajectory written;
  Timestamp_ns t_ns = 1311868164363181123LL;  // an epoch stamp, odd nanoseconds
  for (int i = 0; i < 200; ++i) {
    StampedPose pose;
    pose.t_ns = t_ns;
    t_ns += 33333333 + i;
    pose.p_RB = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)) / 7.0;
    pose.q_RB = Eigen::Quaterniond(uniform(rng), uniform(rng), uniform(rng), uniform(rng)).normalized();
    written.push_back(pose);
  }
  const std::string path = dir.Join("trajectory.tum");
  WriteTumTrajectory(path, written);
  const Trajectory read = ReadTumTrajectory(path);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].t_ns, written[i].t_ns) << i;
    for (int k = 0; k < 3; ++k) ASSERT_EQ(read[i].p_RB(k), written[i].p_RB(k)) << i;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(read[i].q_RB.coeffs()(k), written[i].q_RB.coeffs()(k)) << i;
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
}

TEST(TumTrajectory, WriterRejectsNonFinitePosesAndLeavesNoFile) {
  test::ScopedTempDir dir("tum_bad_write");
  Trajectory trajectory(2);
  trajectory[1].t_ns = 1;
  trajectory[1].p_RB.x() = std::numeric_limits<double>::quiet_NaN();
  const std::string path = dir.Join("bad.tum");
  EXPECT_THAT(ErrorOf([&] { WriteTumTrajectory(path, trajectory); }),
              AllOf(HasSubstr(path), HasSubstr("not finite")));
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
}

TEST(TumTrajectory, BadRowsNameTheFileAndLine) {
  test::ScopedTempDir dir("tum_bad_rows");
  const std::string path = dir.Join("bad.tum");
  const std::string good = "# t tx ty tz qx qy qz qw\n1.0 0 0 0 0 0 0 1\n";
  struct Case {
    std::string second_row;
    std::string expected;
  };
  const Case cases[] = {
      {"2.0 0 0 0 0 0 1\n", "expected 8"},                    // short
      {"2.0 0 0 0 0 0 0 1 5\n", "expected 8"},                // long (a KITTI row, say)
      {"2.0 0 zero 0 0 0 0 1\n", "not a number"},
      {"2.0 0 nan 0 0 0 0 1\n", "not finite"},
      {"2.0 0 0 inf 0 0 0 1\n", "not finite"},
      {"0.5 0 0 0 0 0 0 1\n", "backwards"},
      {"2.0 0 0 0 0 0 0 0\n", "zero norm"},
  };
  for (const Case& c : cases) {
    WriteText(path, good + c.second_row);
    EXPECT_THAT(ErrorOf([&] { ReadTumTrajectory(path); }),
                AllOf(HasSubstr(path + ":3:"), HasSubstr(c.expected)))
        << c.second_row;
  }
}

TEST(TumTrajectory, NormalizesQuaternionsAndKeepsEqualStamps) {
  test::ScopedTempDir dir("tum_normalize");
  const std::string path = dir.Join("t.tum");
  WriteText(path, "1.0 0 0 0 0 0 0 2\n1.0 1 2 3 0 3 0 4\n");
  const Trajectory trajectory = ReadTumTrajectory(path);
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(trajectory[0].q_RB.w(), 1.0);
  EXPECT_DOUBLE_EQ(trajectory[1].q_RB.y(), 0.6);
  EXPECT_DOUBLE_EQ(trajectory[1].q_RB.w(), 0.8);
}

TEST(KittiTrajectory, BadRowsNameTheFileAndLine) {
  test::ScopedTempDir dir("kitti_bad_rows");
  const std::string path = dir.Join("bad.txt");
  WriteText(path, "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_THAT(ErrorOf([&] { ReadKittiTrajectory(path); }),
              AllOf(HasSubstr(path + ":2:"), HasSubstr("expected 12")));
  WriteText(path, "1 0 0 0 0 1 0 0 0 0 1 x\n");
  EXPECT_THAT(ErrorOf([&] { ReadKittiTrajectory(path); }),
              AllOf(HasSubstr(path + ":1:"), HasSubstr("not a number")));
  EXPECT_THAT(ErrorOf([&] { ReadKittiTrajectory(path, 0); }), HasSubstr("period"));
}

TEST(EurocGroundTruth, BadRowsNameTheFileAndLine) {
  test::ScopedTempDir dir("euroc_bad_rows");
  const std::string path = dir.Join("data.csv");
  const std::string row = "1000,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n";
  WriteText(path, "#timestamp,...\n" + row + "2000,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_THAT(ErrorOf([&] { ReadEurocGroundTruth(path); }),
              AllOf(HasSubstr(path + ":3:"), HasSubstr("expected 17")));
  WriteText(path, "#timestamp,...\n" + row + "999,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_THAT(ErrorOf([&] { ReadEurocGroundTruth(path); }),
              AllOf(HasSubstr(path + ":3:"), HasSubstr("backwards")));
  WriteText(path, "1.5,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,0\n");
  EXPECT_THAT(ErrorOf([&] { ReadEurocGroundTruth(path); }),
              AllOf(HasSubstr(path + ":1:"), HasSubstr("not an integer")));
}

TEST(Trajectory, MissingFileIsNamed) {
  const std::string path = "/nonexistent/mimic/trajectory.tum";
  EXPECT_THAT(ErrorOf([&] { ReadTumTrajectory(path); }), HasSubstr(path));
  EXPECT_THAT(ErrorOf([&] { ReadKittiTrajectory(path); }), HasSubstr(path));
  EXPECT_THAT(ErrorOf([&] { ReadEurocGroundTruth(path); }), HasSubstr(path));
}

}  // namespace
}  // namespace mimic::core
