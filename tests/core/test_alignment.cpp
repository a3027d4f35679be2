// Trajectory alignment (Umeyama SE(3)/Sim(3), position + yaw) and timestamp association,
// against transforms and pairings known by construction.

#include "core/alignment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/association.h"
#include "core/error.h"

namespace mimic::core {
namespace {

using ::testing::HasSubstr;

constexpr double kExact = 1e-9;

std::vector<Eigen::Vector3d> RandomPoints(int n, unsigned seed, double extent_m) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-extent_m, extent_m);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(uniform(rng), uniform(rng), uniform(rng));
  return points;
}

std::vector<Eigen::Vector3d> Transform(const Similarity3& S, const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : points) out.push_back(S.Apply(p));
  return out;
}

Similarity3 KnownSimilarity(double scale) {
  Similarity3 S;
  S.scale = scale;
  S.R_RE = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  S.t_RE = Eigen::Vector3d(3.0, -1.5, 0.25);
  return S;
}

TEST(UmeyamaAlignment, RecoversAKnownRigidTransform) {
  const std::vector<Eigen::Vector3d> p_est = RandomPoints(50, 1, 5.0);
  const Similarity3 truth = KnownSimilarity(1.0);
  const Similarity3 S = UmeyamaAlignment(p_est, Transform(truth, p_est), /*with_scale=*/false);
  EXPECT_NEAR(S.scale, 1.0, 0.0);
  EXPECT_TRUE(S.R_RE.isApprox(truth.R_RE, kExact));
  EXPECT_TRUE(S.t_RE.isApprox(truth.t_RE, kExact));
}

TEST(UmeyamaAlignment, RecoversAKnownSimilarity) {
  const std::vector<Eigen::Vector3d> p_est = RandomPoints(50, 2, 5.0);
  const Similarity3 truth = KnownSimilarity(2.75);
  const Similarity3 S = UmeyamaAlignment(p_est, Transform(truth, p_est), /*with_scale=*/true);
  EXPECT_NEAR(S.scale, 2.75, kExact);
  EXPECT_TRUE(S.R_RE.isApprox(truth.R_RE, kExact));
  EXPECT_TRUE(S.t_RE.isApprox(truth.t_RE, kExact));
}

TEST(UmeyamaAlignment, PlanarPointsStillDetermineTheRotation) {
  std::vector<Eigen::Vector3d> p_est = RandomPoints(20, 3, 2.0);
  for (Eigen::Vector3d& p : p_est) p.z() = 0.0;
  const Similarity3 truth = KnownSimilarity(1.0);
  const Similarity3 S = UmeyamaAlignment(p_est, Transform(truth, p_est), false);
  EXPECT_TRUE(S.R_RE.isApprox(truth.R_RE, kExact));
  EXPECT_GT(S.R_RE.determinant(), 0.0);  // a rotation, not the reflection that fits as well
}

TEST(UmeyamaAlignment, RejectsTooFewMismatchedOrCollinearPoints) {
  const std::vector<Eigen::Vector3d> two = RandomPoints(2, 4, 1.0);
  EXPECT_THROW(UmeyamaAlignment(two, two, false), Error);
  EXPECT_THROW(UmeyamaAlignment(RandomPoints(5, 4, 1.0), RandomPoints(6, 4, 1.0), false), Error);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(0.1 * i, 0.2 * i, -0.3 * i);
  try {
    UmeyamaAlignment(line, line, true);
    FAIL() << "collinear points were accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("collinear"));
  }
}

TEST(PositionYawAlignment, RecoversAKnownYawAndTranslation) {
  const std::vector<Eigen::Vector3d> p_est = RandomPoints(40, 5, 3.0);
  for (const Eigen::Vector3d& up : {Eigen::Vector3d(Eigen::Vector3d::UnitY()), Eigen::Vector3d(Eigen::Vector3d::UnitZ())}) {
    Similarity3 truth;
    truth.R_RE = Eigen::AngleAxisd(-2.4, up).toRotationMatrix();
    truth.t_RE = Eigen::Vector3d(-0.5, 1.25, 4.0);
    const Similarity3 S = PositionYawAlignment(p_est, Transform(truth, p_est), up);
    EXPECT_DOUBLE_EQ(S.scale, 1.0);
    EXPECT_TRUE(S.R_RE.isApprox(truth.R_RE, kExact)) << up.transpose();
    EXPECT_TRUE(S.t_RE.isApprox(truth.t_RE, kExact)) << up.transpose();
  }
}

TEST(PositionYawAlignment, KeepsTheUpAxisWhenTheTruthAlsoTilts) {
  // With a tilt in the truth, the best 4-DoF fit still only turns about up.
  const std::vector<Eigen::Vector3d> p_est = RandomPoints(40, 6, 3.0);
  const Similarity3 truth = KnownSimilarity(1.0);
  const Similarity3 S = PositionYawAlignment(p_est, Transform(truth, p_est), Eigen::Vector3d::UnitY());
  EXPECT_TRUE((S.R_RE * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitY(), kExact));
}

TEST(PositionYawAlignment, RejectsPointsWithoutHorizontalSpread) {
  std::vector<Eigen::Vector3d> vertical;
  for (int i = 0; i < 5; ++i) vertical.emplace_back(1.0, 0.5 * i, 2.0);
  EXPECT_THROW(PositionYawAlignment(vertical, vertical, Eigen::Vector3d::UnitY()), Error);
}

TEST(Alignment, ParsesMethodNamesAndAppliesToPoses) {
  EXPECT_EQ(ParseAlignmentMethod("none"), AlignmentMethod::kNone);
  EXPECT_EQ(ParseAlignmentMethod("se3"), AlignmentMethod::kSe3);
  EXPECT_EQ(ParseAlignmentMethod("sim3"), AlignmentMethod::kSim3);
  EXPECT_EQ(ParseAlignmentMethod("posyaw"), AlignmentMethod::kPositionYaw);
  for (const AlignmentMethod m : {AlignmentMethod::kNone, AlignmentMethod::kSe3, AlignmentMethod::kSim3,
                                  AlignmentMethod::kPositionYaw}) {
    EXPECT_EQ(ParseAlignmentMethod(AlignmentMethodName(m)), m);
  }
  EXPECT_THROW(ParseAlignmentMethod("SE3"), Error);

  const Similarity3 S = KnownSimilarity(2.0);
  StampedPose pose;
  pose.t_ns = 42;
  pose.p_RB = Eigen::Vector3d(1.0, 2.0, 3.0);
  pose.q_RB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Trajectory aligned = ApplyAlignment(S, {pose});
  ASSERT_EQ(aligned.size(), 1u);
  EXPECT_EQ(aligned[0].t_ns, 42);
  EXPECT_TRUE(aligned[0].p_RB.isApprox(S.scale * S.R_RE * pose.p_RB + S.t_RE, kExact));
  EXPECT_TRUE(aligned[0].q_RB.toRotationMatrix().isApprox(S.R_RE * pose.q_RB.toRotationMatrix(), kExact));
}

Trajectory Stamps(const std::vector<Timestamp_ns>& stamps) {
  Trajectory trajectory;
  for (const Timestamp_ns t : stamps) {
    StampedPose pose;
    pose.t_ns = t;
    trajectory.push_back(pose);
  }
  return trajectory;
}

TEST(AssociateByTimestamp, PairsEachPoseOfTheShorterWithTheNearestWithinTolerance) {
  const Trajectory reference = Stamps({0, 10, 20, 30, 40, 50});
  const Trajectory estimate = Stamps({9, 26, 44, 100});
  AssociationOptions options;
  options.max_difference_ns = 5;
  const Association a = AssociateByTimestamp(reference, estimate, options);
  // 9 -> 10, 26 -> 30 (4 away, 20 is 6 away), 44 -> 40, 100 -> none.
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.estimate_index, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.reference_index, (std::vector<std::size_t>{1, 3, 4}));
}

TEST(AssociateByTimestamp, IteratesTheShorterTrajectoryEvenWhenItIsTheReference) {
  const Trajectory reference = Stamps({10, 30});
  const Trajectory estimate = Stamps({0, 9, 11, 29, 40});
  AssociationOptions options;
  options.max_difference_ns = 2;
  const Association a = AssociateByTimestamp(reference, estimate, options);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.reference_index, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(a.estimate_index, (std::vector<std::size_t>{1, 3}));  // ties go to the earlier pose
}

TEST(AssociateByTimestamp, AppliesTheOffsetAndReusesPosesOfTheLongerOne) {
  const Trajectory reference = Stamps({100, 200, 300});
  const Trajectory estimate = Stamps({0, 1});
  AssociationOptions options;
  options.max_difference_ns = 10;
  options.estimate_offset_ns = 100;
  const Association a = AssociateByTimestamp(reference, estimate, options);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a.reference_index, (std::vector<std::size_t>{0, 0}));  // not one-to-one, as in evo
  options.estimate_offset_ns = 0;
  EXPECT_EQ(AssociateByTimestamp(reference, estimate, options).size(), 0u);
}

TEST(AssociateByTimestamp, NearestPoseIndexTakesTheFirstOfEqualStamps) {
  const Trajectory trajectory = Stamps({1, 1, 3, 5, 5});
  EXPECT_EQ(NearestPoseIndex(trajectory, 2, 10), 0);  // 1 and 3 tie: the earlier, first of the run
  EXPECT_EQ(NearestPoseIndex(trajectory, 5, 0), 3);
  EXPECT_EQ(NearestPoseIndex(trajectory, 9, 10), 3);
  EXPECT_EQ(NearestPoseIndex(trajectory, 9, 3), -1);
  EXPECT_EQ(NearestPoseIndex(Trajectory{}, 0, 10), -1);
}

TEST(AssociateByIndex, PairsUpToTheShorterLength) {
  const Association a = AssociateByIndex(3, 5);
  EXPECT_EQ(a.reference_index, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.estimate_index, (std::vector<std::size_t>{0, 1, 2}));
  const Trajectory t = Stamps({7, 8, 9});
  EXPECT_EQ(SelectReference(t, a).back().t_ns, 9);
}

}  // namespace
}  // namespace mimic::core
