// Rotation helpers against truth: Eigen's own quaternion algebra, exact formulas evaluated in
// long double, and central differences for every Jacobian.

#include "core/rotation.h"
#include "tests/numeric_diff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace mimic::core {
namespace {

using test::RelativeError;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Accepted norm-based relative error of an analytic Jacobian against central differences.
constexpr double kJacobianTolerance = 1e-6;
// Central-difference step: truncation error ~h², rounding ~eps/h; 1e-5 balances them near
// 1e-11 for these functions of O(1) arguments.
constexpr double kStep = 1e-5;

// Central differences of f: R^n -> R^m at x.
Eigen::MatrixXd NumericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& x, double h = kStep) {
  return test::CentralDifferences(f, x, h);
}

Eigen::Quaterniond RandomUnitQuaternion(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  const Eigen::Vector4d v(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  return QuatFromWxyz(v.normalized());
}

Eigen::Vector3d RandomUnitVector(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng)).normalized();
}

// q and −q are the same rotation.
double QuatDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Vector4d va = QuatToWxyz(a), vb = QuatToWxyz(b);
  return std::min((va - vb).norm(), (va + vb).norm());
}

// ---- Storage form ---------------------------------------------------------------------------

TEST(Rotation, WxyzOrderIsWFirst) {
  const Eigen::Quaterniond q(0.1, 0.2, 0.3, 0.4);  // Eigen's constructor takes w first
  const Eigen::Vector4d v = QuatToWxyz(q);
  EXPECT_EQ(v, Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  const Eigen::Quaterniond back = QuatFromWxyz(Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  EXPECT_EQ(back.w(), 0.1);
  EXPECT_EQ(back.x(), 0.2);
  EXPECT_EQ(back.y(), 0.3);
  EXPECT_EQ(back.z(), 0.4);  // not normalized
}

// ---- q(θ) -----------------------------------------------------------------------------------

TEST(Rotation, QuatFromRotationVectorMatchesAngleAxis) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(0.01, 3.1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d axis = RandomUnitVector(&rng);
    const double a = angle(rng);
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(a, axis));
    const Eigen::Quaterniond q = QuatFromRotationVector(a * axis);
    EXPECT_LT((QuatToWxyz(q) - QuatToWxyz(expected)).norm(), 1e-15) << "angle " << a;
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  }
}

TEST(Rotation, QuatFromRotationVectorIsExactNearZero) {
  // Angles from 1e-12 to 1 rad, spanning the series/closed-form switch, against the exact
  // formula evaluated in long double.
  std::mt19937 rng(2);
  for (double a = 1e-12; a < 1.0; a *= 1.37) {
    const Eigen::Vector3d axis = RandomUnitVector(&rng);
    const Eigen::Vector3d theta = a * axis;
    const Eigen::Quaterniond q = QuatFromRotationVector(theta);
    const long double al = static_cast<long double>(theta.norm());
    const long double w = std::cos(al / 2.0L);
    const long double s = std::sin(al / 2.0L) / al;
    EXPECT_NEAR(q.w(), static_cast<double>(w), 2e-16) << "angle " << a;
    for (int k = 0; k < 3; ++k) {
      const long double vk = s * static_cast<long double>(theta[k]);
      // Relative to |v| = sin(a/2): a few units in the last place.
      EXPECT_NEAR(q.vec()[k], static_cast<double>(vk), 4e-16 * std::sin(a / 2.0))
          << "angle " << a << " component " << k;
    }
  }
}

TEST(Rotation, QuatFromRotationVectorAtZeroIsIdentity) {
  const Eigen::Quaterniond q = QuatFromRotationVector(Eigen::Vector3d::Zero());
  EXPECT_EQ(QuatToWxyz(q), Eigen::Vector4d(1.0, 0.0, 0.0, 0.0));
}

// ---- θ(q) -----------------------------------------------------------------------------------

TEST(Rotation, RotationVectorRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d theta = angle(rng) * RandomUnitVector(&rng);
    const Eigen::Vector3d back = RotationVectorFromQuat(QuatFromRotationVector(theta));
    EXPECT_LT((back - theta).norm(), 1e-13) << theta.transpose();
  }
}

TEST(Rotation, RotationVectorRoundTripNearIdentityIsRelativelyExact) {
  std::mt19937 rng(4);
  for (double a = 1e-14; a < 1e-1; a *= 3.1) {
    const Eigen::Vector3d theta = a * RandomUnitVector(&rng);
    const Eigen::Vector3d back = RotationVectorFromQuat(QuatFromRotationVector(theta));
    EXPECT_LT((back - theta).norm(), 1e-15 * a) << "angle " << a;
  }
  EXPECT_EQ(RotationVectorFromQuat(Eigen::Quaterniond::Identity()), Eigen::Vector3d::Zero());
}

TEST(Rotation, RotationVectorOfNegatedQuaternionIsTheSame) {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q = RandomUnitQuaternion(&rng);
    const Eigen::Quaterniond minus_q = QuatFromWxyz(-QuatToWxyz(q));
    const Eigen::Vector3d a = RotationVectorFromQuat(q);
    const Eigen::Vector3d b = RotationVectorFromQuat(minus_q);
    EXPECT_LT((a - b).norm(), 1e-15);
    EXPECT_LE(a.norm(), kPi + 1e-15);
    // And it is the same rotation.
    EXPECT_LT(QuatDistance(QuatFromRotationVector(a), q), 1e-15);
  }
}

TEST(Rotation, RotationVectorAngleIsReducedToAtMostPi) {
  // A rotation by 3π/2 about +z is a rotation by π/2 about −z.
  const Eigen::Vector3d theta(0.0, 0.0, 1.5 * kPi);
  const Eigen::Vector3d back = RotationVectorFromQuat(QuatFromRotationVector(theta));
  EXPECT_LT((back - Eigen::Vector3d(0.0, 0.0, -0.5 * kPi)).norm(), 1e-14);
  // Exactly π: w = 0.
  const Eigen::Vector3d half_turn = RotationVectorFromQuat(Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0));
  EXPECT_LT((half_turn - Eigen::Vector3d(kPi, 0.0, 0.0)).norm(), 1e-15);
}

TEST(Rotation, RotationVectorOfUnnormalizedQuaternion) {
  const Eigen::Vector3d theta(0.3, -0.2, 0.5);
  const Eigen::Vector4d q = 2.5 * QuatToWxyz(QuatFromRotationVector(theta));
  EXPECT_LT((RotationVectorFromQuat(QuatFromWxyz(q)) - theta).norm(), 1e-15);
}

// ---- dq(θ)/dθ -------------------------------------------------------------------------------

void ExpectQuatJacobianMatchesNumeric(const Eigen::Vector3d& theta) {
  const auto f = [](const Eigen::VectorXd& t) -> Eigen::VectorXd {
    return QuatToWxyz(QuatFromRotationVector(Eigen::Vector3d(t)));
  };
  const Eigen::MatrixXd numeric = NumericJacobian(f, theta);
  const Eigen::Matrix<double, 4, 3> analytic = dQuatFromRotationVector_dTheta(theta);
  EXPECT_LT(RelativeError(analytic, numeric), kJacobianTolerance)
      << "theta " << theta.transpose() << "\nanalytic\n" << analytic << "\nnumeric\n" << numeric;
}

TEST(Rotation, QuatJacobianAtNormalAngles) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> angle(0.05, 3.0);
  for (int i = 0; i < 50; ++i) ExpectQuatJacobianMatchesNumeric(angle(rng) * RandomUnitVector(&rng));
}

TEST(Rotation, QuatJacobianAroundSeriesSwitch) {
  // Both sides of the small-angle series threshold, and a range of small angles.
  std::mt19937 rng(7);
  for (double a = 1e-4; a < 1e-1; a *= 1.5) ExpectQuatJacobianMatchesNumeric(a * RandomUnitVector(&rng));
}

TEST(Rotation, QuatJacobianAtTinyAngle) {
  std::mt19937 rng(8);
  for (int i = 0; i < 10; ++i) ExpectQuatJacobianMatchesNumeric(1e-9 * RandomUnitVector(&rng));
}

TEST(Rotation, QuatJacobianAtZero) {
  ExpectQuatJacobianMatchesNumeric(Eigen::Vector3d::Zero());
  // And exactly the known value [0; I/2].
  Eigen::Matrix<double, 4, 3> expected = Eigen::Matrix<double, 4, 3>::Zero();
  expected.bottomRows<3>() = 0.5 * Eigen::Matrix3d::Identity();
  EXPECT_EQ(dQuatFromRotationVector_dTheta(Eigen::Vector3d::Zero()), expected);
}

// ---- Product matrices -----------------------------------------------------------------------

TEST(Rotation, ProductMatricesMatchEigen) {
  std::mt19937 rng(9);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50; ++i) {
    // Not unit: the product matrices are linear and must hold for any quaternion.
    const Eigen::Quaterniond p(normal(rng), normal(rng), normal(rng), normal(rng));
    const Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
    const Eigen::Vector4d pq = QuatToWxyz(p * q);
    EXPECT_LT((QuatLeftMatrix(p) * QuatToWxyz(q) - pq).norm(), 1e-14 * pq.norm());
    EXPECT_LT((QuatRightMatrix(q) * QuatToWxyz(p) - pq).norm(), 1e-14 * pq.norm());
  }
}

TEST(Rotation, ProductIsHamilton) {
  // i ⊗ j = k in Hamilton's convention (it would be −k in JPL's).
  const Eigen::Quaterniond i(0, 1, 0, 0), j(0, 0, 1, 0);
  EXPECT_EQ(QuatLeftMatrix(i) * QuatToWxyz(j), Eigen::Vector4d(0, 0, 0, 1));
}

// ---- Normalization --------------------------------------------------------------------------

TEST(Rotation, NormalizationAndItsJacobian) {
  std::mt19937 rng(10);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector4d v(normal(rng), normal(rng), normal(rng), normal(rng));
    EXPECT_NEAR(NormalizeWxyz(v).norm(), 1.0, 1e-15);
    EXPECT_LT((NormalizeWxyz(v) * v.norm() - v).norm(), 1e-14 * v.norm());
    const auto f = [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
      return NormalizeWxyz(Eigen::Vector4d(x));
    };
    EXPECT_LT(RelativeError(NormalizationJacobian(v), NumericJacobian(f, v, kStep * v.norm())),
              kJacobianTolerance);
  }
}

// ---- Rotation matrix and its Jacobians ------------------------------------------------------

TEST(Rotation, RotationMatrixMatchesEigenForUnitQuaternions) {
  std::mt19937 rng(11);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q = RandomUnitQuaternion(&rng);
    EXPECT_LT((RotationMatrixFromWxyz(QuatToWxyz(q)) - q.toRotationMatrix()).norm(), 1e-14);
  }
}

TEST(Rotation, RotationMatrixIsQuadraticForm) {
  // For a general q the formula is |q|² R(q/|q|) (documented behaviour).
  const Eigen::Vector4d q(0.9, -0.6, 0.3, 1.2);
  const Eigen::Matrix3d R_unit = QuatFromWxyz(q.normalized()).toRotationMatrix();
  EXPECT_LT((RotationMatrixFromWxyz(q) - q.squaredNorm() * R_unit).norm(), 1e-14);
}

void ExpectRotateJacobiansMatchNumeric(const Eigen::Vector4d& q, const Eigen::Vector3d& x) {
  const auto rotate = [&x](const Eigen::VectorXd& qq) -> Eigen::VectorXd {
    return RotationMatrixFromWxyz(Eigen::Vector4d(qq)) * x;
  };
  const auto rotate_inverse = [&x](const Eigen::VectorXd& qq) -> Eigen::VectorXd {
    return RotationMatrixFromWxyz(Eigen::Vector4d(qq)).transpose() * x;
  };
  EXPECT_LT(RelativeError(dRotate_dWxyz(q, x), NumericJacobian(rotate, q)), kJacobianTolerance)
      << "q " << q.transpose() << " x " << x.transpose();
  EXPECT_LT(RelativeError(dRotateInverse_dWxyz(q, x), NumericJacobian(rotate_inverse, q)),
            kJacobianTolerance)
      << "q " << q.transpose() << " x " << x.transpose();
}

TEST(Rotation, RotateJacobiansAtUnitQuaternions) {
  std::mt19937 rng(12);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d x(normal(rng), normal(rng), normal(rng));
    ExpectRotateJacobiansMatchNumeric(QuatToWxyz(RandomUnitQuaternion(&rng)), x);
  }
  ExpectRotateJacobiansMatchNumeric(Eigen::Vector4d(1, 0, 0, 0), Eigen::Vector3d(0.3, -1, 2));
}

TEST(Rotation, RotateJacobiansAtUnnormalizedQuaternions) {
  std::mt19937 rng(13);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d x(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector4d q(normal(rng), normal(rng), normal(rng), normal(rng));
    ExpectRotateJacobiansMatchNumeric(q, x);
  }
}

TEST(Rotation, RotateJacobianChainedWithNormalizationIsDerivativeOfNormalizedRotation) {
  // The documented recipe for d(R(q/|q|)ᵀ x)/dq at a non-unit q.
  std::mt19937 rng(14);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d x(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector4d q = 1.3 * QuatToWxyz(RandomUnitQuaternion(&rng));
    const auto f = [&x](const Eigen::VectorXd& qq) -> Eigen::VectorXd {
      return RotationMatrixFromWxyz(NormalizeWxyz(Eigen::Vector4d(qq))).transpose() * x;
    };
    const Eigen::Matrix<double, 3, 4> analytic =
        dRotateInverse_dWxyz(NormalizeWxyz(q), x) * NormalizationJacobian(q);
    EXPECT_LT(RelativeError(analytic, NumericJacobian(f, q)), kJacobianTolerance);
  }
}

TEST(Rotation, RotateJacobianAgreesWithNormalizedRotationAlongTangentDirections) {
  // At a unit q, moving along a tangent direction t ⊥ q changes R(q)x exactly as it changes
  // R(q/|q|)x to first order.
  std::mt19937 rng(15);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector4d q = QuatToWxyz(RandomUnitQuaternion(&rng));
    Eigen::Vector4d t(normal(rng), normal(rng), normal(rng), normal(rng));
    t = (t - t.dot(q) * q).normalized();
    const Eigen::Vector3d x(normal(rng), normal(rng), normal(rng));
    const auto g = [&](double h) {
      return Eigen::Vector3d(RotationMatrixFromWxyz(NormalizeWxyz(q + h * t)) * x);
    };
    const Eigen::Vector3d numeric = (g(kStep) - g(-kStep)) / (2.0 * kStep);
    const Eigen::Vector3d analytic = dRotate_dWxyz(q, x) * t;
    EXPECT_LT((analytic - numeric).norm() / numeric.norm(), kJacobianTolerance);
  }
}

TEST(Rotation, SkewIsCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_EQ(Skew(a).transpose(), -Skew(a));
}

// ---- Interface yaw and pitch ----------------------------------------------------------------

TEST(Rotation, YawPitchOfIdentityIsZero) {
  const YawPitch yp = YawPitchOf(Eigen::Quaterniond::Identity());
  EXPECT_EQ(yp.yaw_rad, 0.0);
  EXPECT_EQ(yp.pitch_rad, 0.0);
}

TEST(Rotation, YawAboutWorldUpIsPositiveToTheLeft) {
  const Eigen::Quaterniond q_WI(Eigen::AngleAxisd(30.0 * kDegToRad, Eigen::Vector3d::UnitY()));
  // The optical axis swings toward +x^W, the user's left.
  const Eigen::Vector3d axis_W = q_WI * Eigen::Vector3d::UnitZ();
  EXPECT_GT(axis_W.x(), 0.0);
  EXPECT_NEAR(InterfaceYaw_rad(q_WI), 30.0 * kDegToRad, 1e-15);
  EXPECT_NEAR(InterfacePitch_rad(q_WI), 0.0, 1e-15);
}

TEST(Rotation, PitchingUpIsPositive) {
  // Looking up: the optical axis tilts toward +y^W, a negative rotation about +x^W (left).
  const Eigen::Quaterniond q_WI(Eigen::AngleAxisd(-20.0 * kDegToRad, Eigen::Vector3d::UnitX()));
  EXPECT_GT((q_WI * Eigen::Vector3d::UnitZ()).y(), 0.0);
  EXPECT_NEAR(InterfacePitch_rad(q_WI), 20.0 * kDegToRad, 1e-15);
  EXPECT_NEAR(InterfaceYaw_rad(q_WI), 0.0, 1e-15);
}

TEST(Rotation, YawThenPitchIsRecovered) {
  // Pan by yaw about W's up axis after tilting by pitch about I's x axis.
  for (double yaw_deg = -170.0; yaw_deg <= 170.0; yaw_deg += 17.0) {
    for (double pitch_deg = -80.0; pitch_deg <= 80.0; pitch_deg += 16.0) {
      const Eigen::Quaterniond q_WI =
          Eigen::AngleAxisd(yaw_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-pitch_deg * kDegToRad, Eigen::Vector3d::UnitX());
      const YawPitch yp = YawPitchOf(q_WI);
      EXPECT_NEAR(yp.yaw_rad, yaw_deg * kDegToRad, 1e-13) << yaw_deg << " " << pitch_deg;
      EXPECT_NEAR(yp.pitch_rad, pitch_deg * kDegToRad, 1e-13) << yaw_deg << " " << pitch_deg;
    }
  }
}

TEST(Rotation, RollLeavesYawAndPitchUnchanged) {
  const Eigen::Quaterniond q_WI =
      Eigen::AngleAxisd(25.0 * kDegToRad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(-10.0 * kDegToRad, Eigen::Vector3d::UnitX());
  const YawPitch reference = YawPitchOf(q_WI);
  for (double roll_deg = -180.0; roll_deg <= 180.0; roll_deg += 15.0) {
    const Eigen::Quaterniond rolled =
        q_WI * Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitZ());
    const YawPitch yp = YawPitchOf(rolled);
    EXPECT_NEAR(yp.yaw_rad, reference.yaw_rad, 1e-14) << roll_deg;
    EXPECT_NEAR(yp.pitch_rad, reference.pitch_rad, 1e-14) << roll_deg;
  }
}

TEST(Rotation, YawPitchIgnoreQuaternionScale) {
  const Eigen::Quaterniond q_WI =
      Eigen::AngleAxisd(-40.0 * kDegToRad, Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(15.0 * kDegToRad, Eigen::Vector3d::UnitX());
  const Eigen::Quaterniond scaled = QuatFromWxyz(1.7 * QuatToWxyz(q_WI));
  EXPECT_NEAR(InterfaceYaw_rad(scaled), -40.0 * kDegToRad, 1e-14);
  EXPECT_NEAR(InterfacePitch_rad(scaled), -15.0 * kDegToRad, 1e-14);
}

}  // namespace
}  // namespace mimic::core
