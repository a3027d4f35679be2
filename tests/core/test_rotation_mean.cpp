// core::RotationMean, the orientation sensor's alignment mean of the filter and mimic_refine,
// against sets of rotations whose mean is known by construction: a set symmetric about a
// rotation (with some quaternions given as −q), two rotations about one axis (their midpoint),
// and the normalized quaternion sum written out by hand.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "core/rotation.h"
#include "core/rotation_mean.h"

namespace mimic::core {
namespace {

constexpr double kRotationTolerance_rad = 1e-12;

Eigen::Quaterniond Flipped(const Eigen::Quaterniond& q) { return Eigen::Quaterniond(-q.coeffs()); }

// q_mean ⊗ q(±a e_i) for the three axes: symmetric about q_mean, so that is the mean.
TEST(RotationMean, SetSymmetricAboutARotationHasThatMean) {
  const Eigen::Quaterniond q_mean(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  std::vector<Eigen::Quaterniond> rotations;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double angle_rad : {0.05, -0.05}) {
      const Eigen::Quaterniond q =
          q_mean * QuatFromRotationVector(angle_rad * Eigen::Vector3d::Unit(axis));
      // q and −q are one rotation: the mean must not depend on the sign.
      rotations.push_back(angle_rad > 0.0 ? q : Flipped(q));
    }
  }
  EXPECT_LT(MeanRotation(rotations).angularDistance(q_mean), kRotationTolerance_rad);
  // The first rotation given as −q leaves the mean's rotation unchanged.
  rotations.front() = Flipped(rotations.front());
  EXPECT_LT(MeanRotation(rotations).angularDistance(q_mean), kRotationTolerance_rad);
}

// Two rotations about one axis by α and β: the mean is the rotation by (α + β)/2 about it
// (the sum of two unit quaternions bisects them), however far apart they are.
TEST(RotationMean, TwoRotationsAboutOneAxisHaveTheirMidpoint) {
  const Eigen::Vector3d axis = Eigen::Vector3d(-1.0, 0.5, 2.0).normalized();
  const double alpha_rad = -0.3, beta_rad = 1.9;
  const Eigen::Quaterniond mean = MeanRotation({QuatFromRotationVector(alpha_rad * axis),
                                                Flipped(QuatFromRotationVector(beta_rad * axis))});
  const Eigen::Quaterniond midpoint = QuatFromRotationVector(0.5 * (alpha_rad + beta_rad) * axis);
  EXPECT_LT(mean.angularDistance(midpoint), kRotationTolerance_rad);
}

// Read while adding (as the filter does over its alignment window): after each rotation the
// mean is the normalized sum of the wxyz so far, each in the first one's hemisphere, here
// written out by hand for the identity, then q(0.2 e_z) given as −q.
TEST(RotationMean, RunningMeanIsTheNormalizedSumSoFar) {
  RotationMean mean;
  EXPECT_TRUE(mean.empty());
  mean.Add(Eigen::Quaterniond::Identity());
  EXPECT_EQ(mean.count(), 1);
  EXPECT_LT(mean.Mean().angularDistance(Eigen::Quaterniond::Identity()), kRotationTolerance_rad);
  mean.Add(Flipped(QuatFromRotationVector(Eigen::Vector3d(0.0, 0.0, 0.2))));
  EXPECT_EQ(mean.count(), 2);
  // Sum (1 + cos 0.1, 0, 0, sin 0.1): the rotation by 0.1 about z.
  const Eigen::Quaterniond by_hand =
      QuatFromWxyz(Eigen::Vector4d(1.0 + std::cos(0.1), 0.0, 0.0, std::sin(0.1))).normalized();
  EXPECT_LT(mean.Mean().angularDistance(by_hand), kRotationTolerance_rad);
  EXPECT_NEAR(mean.Mean().angularDistance(Eigen::Quaterniond::Identity()), 0.1,
              kRotationTolerance_rad);
  EXPECT_NEAR(mean.Mean().norm(), 1.0, kRotationTolerance_rad);
}

}  // namespace
}  // namespace mimic::core
