#pragma once
// Helpers shared by the smoother's residual tests (test_smoother_residuals.cpp,
// test_smoother_gyro.cpp): random states, and the check of a cost function's Jacobians in the
// tangent space against central differences.

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "backend/smoother/rotation_manifold.h"
#include "core/rotation.h"
#include "tests/numeric_diff.h"

namespace mimic::backend::smoother::test_util {

using mimic::test::CentralDifferences;
using mimic::test::RelativeError;

inline constexpr double kJacobianTolerance = 1e-6;  // relative (Frobenius) error
inline constexpr double kStep = 1e-6;  // central-difference step (m, rad, quaternion units)
inline constexpr double kDegToRad = M_PI / 180.0;
// "Tens of degrees": rotation vectors drawn with each component in ±kLargeAngle.
inline constexpr double kLargeAngle_rad = 50.0 * kDegToRad;

inline Eigen::Vector3d UniformVector(std::mt19937* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

inline Eigen::Quaterniond RandomRotation(std::mt19937* rng,
                                         double half_range_rad = kLargeAngle_rad) {
  return core::QuatFromRotationVector(UniformVector(rng, half_range_rad));
}

inline Eigen::VectorXd Wxyz(const Eigen::Quaterniond& q) {
  return core::QuatToWxyz(q.normalized());
}

// q ⊞ δ through the manifold under test (used to build the numerical derivatives; the manifold
// itself is checked against an independent formula in test_smoother_residuals.cpp).
inline Eigen::VectorXd ManifoldPlus(const Eigen::VectorXd& q_wxyz,
                                    const Eigen::VectorXd& delta) {
  WorldRotationManifold manifold;
  Eigen::VectorXd out(4);
  manifold.Plus(q_wxyz.data(), delta.data(), out.data());
  return out;
}

// The residual of `cost` at the blocks `x` (ambient values), or an empty vector when the cost
// refuses the point.
inline Eigen::VectorXd EvaluateResidual(const ceres::CostFunction& cost,
                                        const std::vector<Eigen::VectorXd>& x) {
  std::vector<const double*> parameters;
  for (const Eigen::VectorXd& b : x) parameters.push_back(b.data());
  Eigen::VectorXd r(cost.num_residuals());
  if (!cost.Evaluate(parameters.data(), r.data(), nullptr)) return Eigen::VectorXd();
  return r;
}

// Checks every block's Jacobian of `cost` in the tangent space: J_ambient · PlusJacobian
// (WorldRotationManifold for the blocks flagged `rotation`, identity otherwise) against the
// central differences of r(x_b ⊞ δ) with respect to δ at δ = 0.
inline void ExpectTangentJacobiansMatch(const ceres::CostFunction& cost,
                                        const std::vector<Eigen::VectorXd>& x,
                                        const std::vector<bool>& rotation,
                                        const std::string& what) {
  ASSERT_EQ(x.size(), cost.parameter_block_sizes().size()) << what;
  ASSERT_EQ(x.size(), rotation.size()) << what;
  const int m = cost.num_residuals();
  std::vector<const double*> parameters;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(x.size());
  std::vector<double*> jacobians;
  for (size_t b = 0; b < x.size(); ++b) {
    ASSERT_EQ(x[b].size(), cost.parameter_block_sizes()[b]) << what;
    parameters.push_back(x[b].data());
    J[b].resize(m, x[b].size());
    jacobians.push_back(J[b].data());
  }
  Eigen::VectorXd r(m);
  ASSERT_TRUE(cost.Evaluate(parameters.data(), r.data(), jacobians.data())) << what;

  WorldRotationManifold manifold;
  for (size_t b = 0; b < x.size(); ++b) {
    Eigen::MatrixXd J_tangent;
    if (rotation[b]) {
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus_jacobian;
      manifold.PlusJacobian(x[b].data(), plus_jacobian.data());
      J_tangent = J[b] * plus_jacobian;
    } else {
      J_tangent = J[b];
    }
    const int tangent = rotation[b] ? 3 : static_cast<int>(x[b].size());
    const auto perturbed = [&](const Eigen::VectorXd& delta) {
      std::vector<Eigen::VectorXd> y = x;
      y[b] = rotation[b] ? ManifoldPlus(x[b], delta) : Eigen::VectorXd(x[b] + delta);
      return EvaluateResidual(cost, y);
    };
    const Eigen::MatrixXd numeric =
        CentralDifferences(perturbed, Eigen::VectorXd::Zero(tangent), kStep);
    EXPECT_LT(RelativeError(J_tangent, numeric), kJacobianTolerance)
        << what << ", block " << b << "\nanalytic\n" << J_tangent << "\nnumeric\n" << numeric;
  }
}

}  // namespace mimic::backend::smoother::test_util
